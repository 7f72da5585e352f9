#pragma once
/// The human_prediction service: StumbleEvent in, HumanPrediction out (DESIGN.md §5). The
/// predictor (oracle or noisy, libs/online predictor.h) sees only the event's ground-truth
/// fields; a bad truth is logged and reported on Health, and no prediction is published (the
/// arbiter falls back when a round's prediction does not come).

#include <chrono>
#include <cstdint>
#include <memory>

#include "service_support.h"
#include "triprtd/online/predictor.h"
#include "triprtd/transport/endpoint.h"

namespace triprtd::services {

class HumanPredictionService {
 public:
  struct Settings {
    transport::EndpointOptions events;       ///< StumbleEvent reader (defaults: topics.h)
    transport::EndpointOptions predictions;  ///< HumanPrediction writer
  };
  struct Stats {
    std::uint64_t events = 0;
    std::uint64_t predictions = 0;  ///< published
    std::uint64_t bad_input = 0;    ///< events whose truth the predictor refused
    std::uint64_t write_failures = 0;
  };

  /// `health` (may be null) must outlive the service.
  static Result<std::unique_ptr<HumanPredictionService>> Create(
      std::unique_ptr<online::HumanPredictor> predictor, const transport::Participant& participant,
      transport::HealthPublisher* health, const Settings& settings = {});

  /// Sets Health OK, then serves until `stop` is requested; logs a summary at the end.
  void Run(transport::StopSignal& stop);
  /// Waits up to `timeout` for a StumbleEvent, then answers all that arrived; false if none.
  bool Poll(std::chrono::nanoseconds timeout);
  void SetReady();

  const online::HumanPredictor& predictor() const { return *predictor_; }
  const Stats& stats() const { return stats_; }
  const transport::Reader<StumbleEvent>& events() const { return events_; }
  const transport::Writer<HumanPrediction>& predictions() const { return predictions_; }

 private:
  HumanPredictionService(std::unique_ptr<online::HumanPredictor> predictor,
                         transport::Reader<StumbleEvent> events,
                         transport::Writer<HumanPrediction> predictions,
                         transport::HealthPublisher* health);
  void Handle(const StumbleEvent& event);

  std::unique_ptr<online::HumanPredictor> predictor_;
  transport::Reader<StumbleEvent> events_;
  transport::Writer<HumanPrediction> predictions_;
  transport::HealthPublisher* health_;
  Stats stats_;
  LogLimiter warn_limit_;
};

}  // namespace triprtd::services
