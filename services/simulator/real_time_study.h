#pragma once
/// The real-time mode's study (DESIGN.md §5): one stumble per K̄h, k_h drawn in it, run through
/// the deployment with simulated time following the wall clock from the catch, at each added
/// latency; the knee is nominal until the plan arrives and the latency has passed. The same
/// stumbles at every latency; the nominal knee's recoveries are simulated here for reference.

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <vector>

#include "dds_link.h"

namespace triprtd::services {

struct RealTimeRow {
  int added_latency_ms = 0;
  int recovered = 0;
  int recovery_plans = 0;   ///< rounds answered with KNEE_RECOVERY
  int without_command = 0;  ///< rounds whose KneeCommand never came
  std::vector<std::uint64_t> requests_without_command;
  int ticks_plan_not_applied = 0;  ///< ticks answered without the plan they asked for
  std::map<experiment::TrialCause, int> causes;
  double plan_applied_median_ms = 0, plan_applied_max_ms = 0;  ///< from the catch
  int Count(experiment::TrialCause cause) const;
};

struct RealTimeStudy {
  int stumbles = 0;               ///< per latency
  int nominal_recovered = 0;      ///< of those, with the nominal knee throughout
  std::vector<RealTimeRow> rows;  ///< per added latency, in the order asked
};

/// `progress(row, stumbles)` after each latency. Only the step lengths of settings.only_steps (all
/// if empty); k_h drawn from settings.seed's stream 7.
RealTimeStudy RunRealTimeStudy(
    DdsExperimentLink& link, const biped::BipedModel& model,
    const std::vector<experiment::StepLengthInputs>& steps,
    const experiment::ExperimentSettings& settings, const std::vector<int>& latencies_ms,
    const std::function<void(const RealTimeRow&, int stumbles)>& progress = {});

}  // namespace triprtd::services
