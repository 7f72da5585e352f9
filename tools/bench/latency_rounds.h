#pragma once
/// The latency benchmark's measurements (tools/bench/README.md): planning rounds
/// through a running deployment (stumble event → knee command), the bare DDS round trip between
/// two processes, and the sequential in-process planner on the same rounds.

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "service_support.h"
#include "soak_monitor.h"
#include "triprtd/transport/endpoint.h"

namespace triprtd::bench {

/// One measured round as the bench saw it: what it asked, when, and what came back.
struct RoundRecord {
  int round = 0;  ///< index in the series, warm-up included
  std::uint64_t request_id = 0;
  int step = 0, kh_index = 0;
  double sent_unix_s = 0;  ///< the StumbleEvent's write [s since the epoch]
  double e2e_us = -1;      ///< write → its KneeCommand taken; -1: none within 2 s (lost)
  enum Mode { kRecovery, kFallback, kLost } mode = kLost;
  double kp_star = 0;
  int kp_index = -1;
  std::string reason;
};

/// One series of planning rounds: end-to-end times and, with the breakdown, the bench's view of
/// each hop [µs from the StumbleEvent's write].
struct RoundSeries {
  std::vector<double> e2e, to_first_result, to_last_result, to_prediction;
  /// What the workers say of themselves (PlanResult): the reachable set's composition, and
  /// taken from the reader → handed to the writer.
  std::vector<double> worker_reach_us, worker_total_us;
  int fallbacks = 0, lost = 0;
  std::vector<RoundRecord> rounds;  ///< the measured ones, in order
  /// With result counting: the measured rounds' PlanResults by status ("feasible", "deadline", …).
  std::map<std::string, int> result_statuses;
};

/// The bench's endpoints on the deployment: it writes StumbleEvents and reads KneeCommands;
/// with `breakdown` it also watches each round's HumanPrediction and PlanResults (its polling
/// adds load).
class RoundClient {
 public:
  /// `count_results`: also read every PlanResult (one more reader on the topic, so only where
  /// the statuses matter, e.g. the Ipopt runs' deadline expiries).
  static Result<RoundClient> Create(const transport::Participant& participant, bool breakdown,
                                    bool count_results = false);
  /// Waits until the arbiter, the prediction and the `worker_processes` planner_worker
  /// processes have matched and every planning service says it serves (readiness.h).
  Result<void> AwaitDeployment(const transport::Participant& participant, int worker_processes,
                               transport::StopSignal* stop);

  struct Series {
    const char* what;
    int count = 0, warmup = 0;
    std::chrono::milliseconds gap{0};  ///< between a round's KneeCommand and the next StumbleEvent
    int workers = 10;
    services::SoakMonitor* monitor = nullptr;  ///< sampled every `window` measured rounds
    int window = 1000;
  };
  /// Round i uses step length i mod steps and K̄h (i / steps) mod workers; a round waits up to
  /// 2 s for its command (else it is lost).
  RoundSeries Run(const services::Bundle& bundle, const Series& series);

 private:
  RoundClient() = default;
  std::optional<transport::Writer<StumbleEvent>> events_;
  std::optional<transport::Reader<KneeCommand>> commands_;
  std::optional<transport::Reader<HumanPrediction>> predictions_seen_;
  std::optional<transport::Reader<PlanResult>> results_seen_;
  bool breakdown_ = false;
  std::uint64_t next_id_ = 0;
};

/// The echo side of the bare round trip: sends every ping straight back until stopped.
int RunEcho(const services::ServiceOptions& options);
/// `pings` bare round trips to an echo process this starts (argv0 --echo …) on the same
/// profile and domain [µs]; the first 50 are a warm-up.
std::vector<double> BareRoundTrips(const services::ServiceRuntime& rt,
                                   const services::ServiceOptions& options, const char* argv0,
                                   int pings);
/// What the in-process planner decides for (step, K̄h index): the reference a round's
/// decision is compared with (the outage study: the first decision equal to it after a restart).
struct InProcessDecision {
  int step = 0, kh_index = 0;
  bool recovery = false;
  double kp_star = 0;
  int kp_index = -1;
};
std::vector<InProcessDecision> InProcessDecisions(const services::Bundle& bundle, int workers);

/// The same rounds' subproblems planned one after another in this process [µs per round]: the
/// exact path, or with `ipopt` the Ipopt path (each subproblem with `ipopt_deadline_s` of CPU
/// time, as the paper ran its 10; the Ipopt deadlines hit are added to `deadlines`).
std::vector<double> SequentialInProcess(const services::Bundle& bundle, int requests, int workers,
                                        bool ipopt = false, double ipopt_deadline_s = 0.075,
                                        int* deadlines = nullptr);

}  // namespace triprtd::bench
