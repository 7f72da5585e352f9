#pragma once
/// The planner_worker service (DESIGN.md §5): one process hosting the planner workers of the K̄p
/// subintervals it owns (1 to N of them, online::WorkerGroup). It reads StumbleEvent and
/// HumanPrediction itself, joins them by request id like the arbiter does, and plans the round
/// as soon as both are in — every owned K̄p in index order on the calling thread, each
/// PlanResult written the moment it is solved. The round's deadline runs from the StumbleEvent's
/// arrival here, in wall time: a K̄p not started by then is answered PLAN_DEADLINE, and Ipopt
/// stops at it. PlanRequest is still served, off the critical path, for a re-plan with other
/// settings (its deadline runs from its own arrival).
///
/// Ipopt 3.11.9 with MUMPS must never solve in two threads of a process at once: Poll/Run are
/// called from one thread, and only exact-path rounds are split over `threads`.

#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include "round_inputs.h"
#include "service_support.h"
#include "triprtd/online/round_joiner.h"
#include "triprtd/online/worker_group.h"
#include "triprtd/transport/data_wait.h"
#include "triprtd/transport/endpoint.h"

namespace triprtd::services {

class PlannerWorkerService {
 public:
  struct Settings {
    online::KpOwnership ownership;  ///< the K̄p this process plans (KpOwnership's factories)
    /// Threads an exact-path round is split over (1..64; Ipopt rounds always use one).
    int threads = 1;
    RoundSettings round;             ///< what each round asks: solver, cost, deadline
    double pending_timeout_s = 3.0;  ///< an unjoined event/prediction is dropped after this [s]
    std::size_t max_pending = 64;    ///< unjoined rounds kept at most
    transport::EndpointOptions events, predictions, requests;  ///< inputs (defaults: topics.h)
    transport::EndpointOptions results;                        ///< PlanResult writer
    /// Benchmark only: answer each round at once with PLAN_DEADLINE and plan nothing, so that
    /// the latency bench measures the deployment's messaging floor (the arbiter then falls
    /// back every round). Never in a deployment that drives a knee.
    bool messaging_only = false;
  };
  struct Stats {
    std::uint64_t rounds = 0;    ///< rounds joined from StumbleEvent + HumanPrediction
    std::uint64_t requests = 0;  ///< PlanRequests (re-plans) handled
    std::uint64_t results = 0;   ///< PlanResults written
    std::uint64_t feasible = 0;
    std::uint64_t unplanned = 0;  ///< K̄p answered PLAN_DEADLINE because their turn came too late
    std::uint64_t bad_input = 0;  ///< answered PLAN_BAD_INPUT, or inputs that opened no round
    std::uint64_t write_failures = 0;
  };

  /// `context` and `health` (may be null) must outlive the service. Fails for an endpoint that
  /// cannot be created or a deadline that is not positive.
  static Result<std::unique_ptr<PlannerWorkerService>> Create(
      const online::PlanningContext& context, const transport::Participant& participant,
      transport::HealthPublisher* health, const Settings& settings);

  /// Sets Health OK once its inputs have writers, then serves until `stop` is requested; logs a
  /// summary at the end.
  void Run(transport::StopSignal& stop);
  /// Waits up to `timeout` for an input, takes everything that arrived and plans every round
  /// (and re-plan) that is complete; false if nothing came.
  bool Poll(std::chrono::nanoseconds timeout);
  /// Health OK with what this process serves (Run calls it).
  void SetReady();
  /// "serving K_p 0, 5 of 10 (exact, deadline 75 ms)": the ready line and Health message.
  std::string ServingMessage() const;

  const online::WorkerGroup& group() const { return group_; }
  const Stats& stats() const { return stats_; }
  const transport::Reader<StumbleEvent>& events() const { return events_; }
  const transport::Reader<HumanPrediction>& predictions() const { return predictions_; }
  const transport::Reader<PlanRequest>& requests() const { return requests_; }
  const transport::Writer<PlanResult>& results() const { return results_; }

 private:
  using Joiner = online::RoundJoiner<StumbleEvent, HumanPrediction>;

  PlannerWorkerService(const online::PlanningContext& context,
                       transport::Reader<StumbleEvent> events,
                       transport::Reader<HumanPrediction> predictions,
                       transport::Reader<PlanRequest> requests,
                       transport::Writer<PlanResult> results, transport::HealthPublisher* health,
                       const Settings& settings);
  void TakeInputs(double now_s);
  // Plans `request` on every owned K̄p; `started_s` is when its deadline starts to run.
  void PlanRound(const PlanRequest& request, double started_s);
  void Write(const online::PlanResultData& result, const PlanRequest& request);
  void Warn(const std::string& message);

  online::WorkerGroup group_;
  transport::Reader<StumbleEvent> events_;
  transport::Reader<HumanPrediction> predictions_;
  transport::Reader<PlanRequest> requests_;
  transport::Writer<PlanResult> results_;
  transport::DataWait inputs_;  // after the readers it waits on
  transport::HealthPublisher* health_;
  Settings settings_;
  Joiner joiner_;
  Stats stats_;
  LogLimiter warn_limit_;
};

}  // namespace triprtd::services
