#pragma once
/// What the deployment adds to the experiment's report (tools/experiment/dds_report.h writes it):
/// latencies measured over DDS, and the comparison of its decisions with the in-process planner
/// (DESIGN.md §5: in deterministic mode the deployment must decide exactly what the in-process run
/// decides).

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "dds_link.h"

namespace triprtd::services {

/// [µs]: the experiment's timing statistics.
using LatencyStats = experiment::Stats;
using experiment::StatsOf;

struct DeploymentSummary {
  std::string where;
  int rounds = 0, missing_commands = 0, fallbacks = 0, missing_results = 0;
  std::vector<std::uint64_t> requests_without_command;  ///< of the kept rounds (the K̄h run)
  LatencyStats event_to_command_us;  ///< StumbleEvent written → KneeCommand read, per round
  LatencyStats tick_round_trip_us;   ///< SensorState written → KneeTorque read, per tick
  std::uint64_t ticks = 0;
  int waited_ticks = 0;  ///< deterministic ticks that waited for the tracker's KneeCommand
  std::map<std::string, std::uint64_t> written, taken;  ///< by this process, per topic
  // Comparison with the in-process planner (only with --compare-in-process).
  int decisions_compared = 0, decisions_equal = 0;
  int subproblems_compared = 0, feasible_sets_equal = 0;
  int trials_compared = 0, trial_outcomes_equal = 0;  ///< cause per trial, for equal decisions
  /// Of those trials, the ones whose heel strike (experiment::LandingPoint) is the in-process
  /// one to 1e-9, or that had none in both.
  int landings_equal = 0;
  double max_kp_difference = 0, max_interval_difference = 0;
  std::vector<std::string> mismatches;  ///< the first few, described
};

DeploymentSummary Summarise(const DdsExperimentLink& link,
                            const experiment::ExperimentResult& result);
/// Plans every K̄h again in this process (experiment::PlanInProcess, exact path) and compares:
/// per K̄h the feasibility, the chosen subinterval and k_p* (within 1e-9); per subproblem the
/// status and the exact feasible set (interval ends within 1e-9).
void CompareWithInProcess(const biped::BipedModel& model,
                          const std::vector<experiment::StepLengthInputs>& steps,
                          const experiment::ExperimentSettings& settings,
                          const DdsExperimentLink& link, const experiment::ExperimentResult& result,
                          DeploymentSummary* summary);

}  // namespace triprtd::services
