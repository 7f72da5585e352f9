#pragma once
/// The arbiter service (DESIGN.md §5): joins each StumbleEvent with its HumanPrediction (by
/// request id, in either order) to open the round — the planner workers join the same two
/// themselves and are already planning, so nothing is relayed to them — collects the N
/// PlanResults until the decision is settled (ArbiterCore::Settled: all N in, or the zero
/// cost's first feasible K̄p in order) or the deadline has passed since the StumbleEvent came,
/// decides with online::ArbiterCore and writes the KneeCommand: KNEE_RECOVERY with k_p*, or
/// KNEE_FALLBACK with the reason. Every round that starts ends in a command, also when an
/// input is malformed, a prediction never comes, workers are down, or the service stops
/// mid-round.
///
/// One round at a time, in order of arrival (the experiment runs rounds sequentially); inputs
/// for other rounds wait in a small bounded map. The round's id is the StumbleEvent's, so
/// every message of a round carries it; results for any other id are stale.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "service_support.h"
#include "triprtd/online/arbiter_core.h"
#include "triprtd/online/round_joiner.h"
#include "triprtd/transport/endpoint.h"
#include "wire.h"

namespace triprtd::services {

class ArbiterService {
 public:
  struct Settings {
    int workers = 10;  ///< N: worker i owns K̄p = [i/N, (i+1)/N]; 1..32
    /// planner_worker processes hosting the N workers (a process may own several K̄p); Run
    /// waits for this many PlanResult writers. 0: one per worker.
    int worker_processes = 0;
    RoundSettings round;             ///< the deadline, and the solver every result must come from
    double pending_timeout_s = 3.0;  ///< an unjoined event/prediction is dropped after this [s]
    std::size_t max_pending = 64;    ///< unjoined rounds kept at most (the oldest goes first)
    /// Run waits this long at start for every worker process's PlanResult writer to be matched.
    std::chrono::milliseconds startup_wait{10000};
    transport::EndpointOptions events, predictions, results;  ///< defaults: topics.h
    /// Transient local: a reader that matches this arbiter late still gets its commands.
    transport::EndpointOptions commands{"", std::string(transport::kReliableTransientLocal)};
  };
  struct Stats {
    std::uint64_t rounds = 0;          ///< rounds opened
    std::uint64_t recoveries = 0;      ///< KNEE_RECOVERY commands
    std::uint64_t fallbacks = 0;       ///< KNEE_FALLBACK commands (all causes)
    std::uint64_t bad_input = 0;       ///< malformed StumbleEvents / HumanPredictions
    std::uint64_t expired = 0;         ///< unjoined inputs dropped (timeout or map full)
    std::uint64_t ignored = 0;         ///< repeated inputs for a round already started or pending
    std::uint64_t after_decision = 0;  ///< results for the last round that came after its decision
    std::uint64_t write_failures = 0;
  };

  /// `health` (may be null) must outlive the service. Fails for settings out of range or an
  /// endpoint that cannot be created.
  static Result<std::unique_ptr<ArbiterService>> Create(const transport::Participant& participant,
                                                        transport::HealthPublisher* health,
                                                        Settings settings);

  /// Waits (up to settings.startup_wait) until every worker process is matched, sets Health
  /// OK, then serves until `stop` is requested; decides a round still open (so
  /// its command is written) and logs a summary, the results' statistics included.
  void Run(transport::StopSignal& stop);
  /// One step: waits up to `timeout` (less while a round's deadline is nearer) for the input
  /// the service needs next, takes everything that arrived, and advances the round.
  void Poll(std::chrono::nanoseconds timeout);
  void SetReady();
  void WaitForWorkers(transport::StopSignal& stop);
  /// Decides the open round now, if there is one (used at shutdown).
  void FinishOpenRound();

  bool round_open() const { return round_.has_value(); }
  std::size_t pending() const { return joiner_.pending(); }
  const online::ArbiterCore& core() const { return core_; }
  const Stats& stats() const { return stats_; }
  const Settings& settings() const { return settings_; }
  const transport::Reader<PlanResult>& results() const { return results_; }
  const transport::Reader<StumbleEvent>& events() const { return events_; }
  const transport::Reader<HumanPrediction>& predictions() const { return predictions_; }
  const transport::Writer<KneeCommand>& commands() const { return commands_; }
  /// One line: the round and result counts (the shutdown summary).
  std::string Summary() const;

 private:
  using Joiner = online::RoundJoiner<StumbleEvent, HumanPrediction>;
  struct Round {
    StumbleEvent event;
    HumanPrediction prediction;
    double event_seen_s = 0;
    std::string bad_result;  ///< the first accepted PLAN_BAD_INPUT detail, for the reason
  };

  ArbiterService(transport::Reader<StumbleEvent> events,
                 transport::Reader<HumanPrediction> predictions,
                 transport::Reader<PlanResult> results, transport::Writer<KneeCommand> commands,
                 transport::HealthPublisher* health, Settings settings);

  void TakeInputs(double now_s);
  void TakeResults(double now_s);
  void OfferResult(const PlanResult& result);
  // Logs a malformed input, then does what the joiner's notices say.
  void Handle(const online::JoinOffer& offer, const std::string& what, std::uint64_t request_id,
              std::uint32_t trial_id);
  void Handle(std::vector<online::JoinNotice>& notices);
  void StartNextRound();
  void FinishRound(double now_s);
  void WriteCommand(const KneeCommand& command);
  void BadInput(const std::string& message);

  online::ArbiterCore core_;
  transport::Reader<StumbleEvent> events_;
  transport::Reader<HumanPrediction> predictions_;
  transport::Reader<PlanResult> results_;
  transport::Writer<KneeCommand> commands_;
  transport::HealthPublisher* health_;
  Settings settings_;
  Stats stats_;
  Joiner joiner_;
  std::optional<Round> round_;
  struct Early {
    PlanResult result;
    double held_s = 0;
  };
  std::deque<Early> early_;  // results that came before their round opened here
  int worker_processes_ = 0;
  bool degraded_ = false;
  LogLimiter warn_limit_;
};

}  // namespace triprtd::services
