#pragma once
/// Configuration of the offline pipeline (deploy/config/offline.yaml documents every key).

#include <filesystem>
#include <map>
#include <string>

#include "triprtd/common/result.h"
#include "triprtd/gait/gait_analysis.h"
#include "triprtd/gait/gait_design.h"
#include "triprtd/stumble/recovery_library.h"
#include "triprtd/targetset/target_set.h"
#include "triprtd/tracking/knee_tracker.h"

namespace triprtd::offline {

struct OfflineConfig {
  std::filesystem::path file;         ///< the config file itself
  std::string text;                   ///< its content
  /// Each top-level section re-emitted by yaml-cpp (comments and layout dropped): a stage
  /// hashes only the sections it reads, so editing `stumbles:` does not re-solve the gaits.
  std::map<std::string, std::string> section_text;
  std::filesystem::path params_file;
  std::string parameter_set = "rabbit";
  std::filesystem::path seed_simulation;
  double step_length_min = 0.30, step_length_max = 0.55;
  int step_length_count = 10;
  gait::GaitDesign design;            ///< step_length is set per gait
  gait::AnalysisSettings analysis;

  // ---- stumbles ----
  /// The toe catch and the human's recovery; hold_torque_limit and retraction_rate are set
  /// per step length from the two ends below (linear in step length).
  stumble::ToeCatchConfig toe_catch;
  double hold_torque_limit_shortest = 10, hold_torque_limit_longest = 2;  ///< [N·m]
  double retraction_rate_shortest = 1, retraction_rate_longest = 0;       ///< [rad/s]
  stumble::StumbleRunSettings stumble_run;
  stumble::KneeSearchSettings knee_search;

  // ---- target sets ----
  targetset::TargetSetSettings target_sets;
  double knee_tick = 1e-3;  ///< [s]; 0 = continuous tracking
};

/// The toe-catch config of step length L within [L_min, L_max].
stumble::ToeCatchConfig ToeCatchFor(const OfflineConfig& config, double step_length);
/// How trials (and the target sets' stumble-step check) track the planned knee at this step
/// length: the toe catch's knee gains and torque limit, sampled at targetsets.knee_tick.
tracking::KneeTrackingSettings KneeTrackingFor(const OfflineConfig& config, double step_length);

/// Loads and checks the file; errors name the file, line and key.
Result<OfflineConfig> LoadOfflineConfig(const std::filesystem::path& file);


}  // namespace triprtd::offline
