#include "human_prediction_service.h"

#include <string>

#include <spdlog/spdlog.h>

#include "readiness.h"

#include "wire.h"

namespace triprtd::services {

Result<std::unique_ptr<HumanPredictionService>> HumanPredictionService::Create(
    std::unique_ptr<online::HumanPredictor> predictor, const transport::Participant& participant,
    transport::HealthPublisher* health, const Settings& settings) {
  if (predictor == nullptr) return Fail("human_prediction: no predictor");
  auto events = transport::Reader<StumbleEvent>::Create(participant, settings.events);
  if (!events) return std::unexpected(events.error());
  auto predictions = transport::Writer<HumanPrediction>::Create(participant, settings.predictions);
  if (!predictions) return std::unexpected(predictions.error());
  return std::unique_ptr<HumanPredictionService>(new HumanPredictionService(
      std::move(predictor), std::move(*events), std::move(*predictions), health));
}

HumanPredictionService::HumanPredictionService(std::unique_ptr<online::HumanPredictor> predictor,
                                               transport::Reader<StumbleEvent> events,
                                               transport::Writer<HumanPrediction> predictions,
                                               transport::HealthPublisher* health)
    : predictor_(std::move(predictor)),
      events_(std::move(events)),
      predictions_(std::move(predictions)),
      health_(health) {}

void HumanPredictionService::Handle(const StumbleEvent& event) {
  ++stats_.events;
  Result<online::HumanPredictionData> prediction = predictor_->Predict(
      event.request_id(), event.trial_id(), human_prediction::TruthFromWire(event));
  if (!prediction) {
    ++stats_.bad_input;
    const std::string message = "StumbleEvent request " + std::to_string(event.request_id()) +
                                " (trial " + std::to_string(event.trial_id()) +
                                "): no prediction: " + prediction.error().message;
    if (warn_limit_.Allow()) {
      const std::uint64_t more = warn_limit_.TakeSuppressed();
      if (more > 0) {
        spdlog::warn("human_prediction: {} ({} more suppressed)", message, more);
      } else {
        spdlog::warn("human_prediction: {}", message);
      }
    }
    if (health_ != nullptr) health_->ReportError(message);
    return;
  }
  if (Result<void> ok = predictions_.Write(human_prediction::ToWire(*prediction)); !ok) {
    ++stats_.write_failures;
    spdlog::error("human_prediction: {}", ok.error().message);
    if (health_ != nullptr) health_->ReportError(ok.error().message);
    return;
  }
  ++stats_.predictions;
  spdlog::debug("human_prediction: request {} trial {}: K_h [{}, {}] ({}), truth k_h {}",
                prediction->request_id, prediction->trial_id, prediction->kh_lo, prediction->kh_hi,
                prediction->predictor, event.truth_kh());
}

bool HumanPredictionService::Poll(std::chrono::nanoseconds timeout) {
  if (!events_.WaitFor(timeout)) return false;
  bool any = false;
  for (const StumbleEvent& event : events_.Take()) {
    any = true;
    Handle(event);
  }
  return any;
}

void HumanPredictionService::SetReady() {
  const std::string message = std::string("serving, predictor ") + predictor_->name();
  AnnounceReady(health_, message);
  spdlog::info("human_prediction: {}", message);
}

void HumanPredictionService::Run(transport::StopSignal& stop) {
  InputGate gate("human_prediction", {{"StumbleEvent", [this] { return events_.matched(); }}},
                 kInputWait);
  while (!stop.stop_requested()) {
    if (gate.Opens()) SetReady();
    Poll(std::chrono::milliseconds(50));
  }
  spdlog::info(
      "human_prediction: stopping: {} events, {} predictions, {} bad input, {} write failures",
      stats_.events, stats_.predictions, stats_.bad_input, stats_.write_failures);
}

}  // namespace triprtd::services
