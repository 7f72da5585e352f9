#pragma once
/// The outage study's figures (tools/bench/README.md, "Outage study"): one service instance
/// SIGKILLed during a latency-bench run under the launcher's default restart policy, judged from
/// the launcher's status file (when it died, when its replacement said READY=1) and the bench's
/// rounds file (every round's send time, its KneeCommand, and the in-process planner's decision
/// for the same step and K̄h). Pure: JSON in, figures out.

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "triprtd/common/result.h"

namespace triprtd::bench {

struct OutageRow {
  std::string kind;      ///< the service (status file `service`)
  std::string instance;  ///< the one killed
  std::string cause;     ///< how it ended ("signal SIGKILL")
  int restarts = 0;
  bool failed = false;                  ///< past its restart limit
  std::optional<double> time_to_ready;  ///< replacement start → READY=1 [s]
  std::optional<double> outage;         ///< death → the replacement's READY=1 [s]
  int rounds = 0;                       ///< measured rounds of the run
  /// Rounds whose time in flight (send → command, or the bench's 2 s wait) overlaps the outage.
  int rounds_in_outage = 0;
  int fallbacks_in_outage = 0;  ///< of them answered KNEE_FALLBACK
  int degraded_in_outage = 0;   ///< of them decided otherwise than the in-process planner
  int without_command = 0;      ///< rounds of the whole run without a KneeCommand
  int without_command_in_outage = 0;
  int unequal_before_kill = 0;       ///< decided otherwise than in process before the death
  double max_wait_in_outage_ms = 0;  ///< longest send → command among the outage's rounds
  double max_wait_ms = 0;            ///< … of the whole run
  int over_deadline = 0;             ///< answered rounds that waited longer than deadline + 10 ms
  /// From the replacement's READY=1 to the send of the first round decided as in process.
  std::optional<double> first_equal_after_ready;
  int unequal_after_ready = 0;  ///< rounds sent after READY=1 decided otherwise
};

/// The row of one run: `status` (the launcher's --status-file at the end), `rounds` (the bench's
/// --rounds-file), `instance` the one that was killed. Errors name what is missing.
Result<OutageRow> AnalyseOutage(const nlohmann::json& status, const nlohmann::json& rounds,
                                const std::string& instance, double deadline_ms);

/// One pass of the real-time experiment (realtime.json's row).
struct RealTimePass {
  int trials = 0, recovered = 0, recovery_plans = 0, without_command = 0, transport = 0;
};

/// One instance SIGKILLed during the real-time experiment (deploy/system/outage_experiment.yaml:
/// two passes of the same stumbles), beside a run with nothing killed.
struct ExperimentOutageRow {
  std::string kind, instance, cause;
  int restarts = 0;
  bool failed = false;
  std::optional<double> time_to_ready, outage;  ///< as OutageRow [s]
  std::vector<RealTimePass> passes, baseline;
};

/// `realtime` and `baseline`: the simulator's realtime.json of the run and of the undisturbed one.
Result<ExperimentOutageRow> AnalyseExperimentOutage(const nlohmann::json& status,
                                                    const nlohmann::json& realtime,
                                                    const nlohmann::json& baseline,
                                                    const std::string& instance);
/// Respawn to ready ≤ 2 s; no round without a KneeCommand unless the arbiter was the one down;
/// the pass after the respawn (the last) has the baseline's recovery plans.
std::vector<std::string> ExperimentOutageMisses(const ExperimentOutageRow& row);

nlohmann::json OutageJson(const std::vector<OutageRow>& rows, double deadline_ms,
                          const std::vector<ExperimentOutageRow>& experiment = {});
std::string ExperimentOutageMarkdown(const std::vector<ExperimentOutageRow>& rows);
/// The table with its reading: targets (respawn to ready ≤ 2 s; rounds without a command only
/// while the arbiter is down; no wait past deadline + 10 ms while workers or the prediction
/// are down) and whether each row meets them.
std::string OutageMarkdown(const std::vector<OutageRow>& rows, double deadline_ms,
                           const std::string& setup);

/// The targets a row must meet; empty when it does, else one line per miss.
std::vector<std::string> OutageMisses(const OutageRow& row, double deadline_ms);

}  // namespace triprtd::bench
