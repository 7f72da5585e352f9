#pragma once
/// The planner_worker service: PlanRequest in, PlanResult out, for one K̄p subinterval
/// (DESIGN.md §5). One request at a time on the calling thread — Ipopt 3.11.9 with MUMPS must
/// never solve in two threads of a process at once — so Poll/Run are called from one thread.

#include <chrono>
#include <cstdint>
#include <memory>

#include "service_support.h"
#include "triprtd/online/worker_core.h"
#include "triprtd/transport/endpoint.h"

namespace triprtd::services {

class PlannerWorkerService {
 public:
  struct Settings {
    int worker_id = 0;      ///< I, in [0, subintervals)
    int subintervals = 10;  ///< N: this worker owns K̄p = reach::UniformSubinterval(I, N)
    transport::EndpointOptions requests;  ///< PlanRequest reader (defaults: topics.h)
    transport::EndpointOptions results;   ///< PlanResult writer
    /// Benchmark only: answer each request at once with PLAN_DEADLINE and plan nothing, so
    /// that the latency bench measures the deployment's messaging floor (the arbiter then
    /// falls back every round). Never in a deployment that drives a knee.
    bool messaging_only = false;
  };
  struct Stats {
    std::uint64_t requests = 0;  ///< handled
    std::uint64_t feasible = 0;
    std::uint64_t bad_input = 0;  ///< answered PLAN_BAD_INPUT
    std::uint64_t write_failures = 0;
  };

  /// `context` and `health` (may be null) must outlive the service. Fails for a worker id
  /// outside [0, subintervals) or an endpoint that cannot be created.
  static Result<std::unique_ptr<PlannerWorkerService>> Create(
      const online::PlanningContext& context, const transport::Participant& participant,
      transport::HealthPublisher* health, const Settings& settings);

  /// Sets Health OK, then serves until `stop` is requested; logs a summary at the end.
  void Run(transport::StopSignal& stop);
  /// Waits up to `timeout` for a request, then answers every request that has arrived, one
  /// at a time; false if none came.
  bool Poll(std::chrono::nanoseconds timeout);
  /// Health OK with what this worker serves (Run calls it).
  void SetReady();
  /// "serving K_p [lo, hi] as worker I": the ready line and Health message.
  std::string ServingMessage() const;

  const online::WorkerCore& core() const { return core_; }
  const Stats& stats() const { return stats_; }
  const transport::Reader<PlanRequest>& requests() const { return requests_; }
  const transport::Writer<PlanResult>& results() const { return results_; }

 private:
  PlannerWorkerService(const online::PlanningContext& context,
                       transport::Reader<PlanRequest> requests,
                       transport::Writer<PlanResult> results, transport::HealthPublisher* health,
                       const Settings& settings);
  void Handle(const PlanRequest& request, std::chrono::steady_clock::time_point taken);

  online::WorkerCore core_;
  transport::Reader<PlanRequest> requests_;
  transport::Writer<PlanResult> results_;
  transport::HealthPublisher* health_;
  Settings settings_;
  Stats stats_;
  LogLimiter warn_limit_;
};

}  // namespace triprtd::services
