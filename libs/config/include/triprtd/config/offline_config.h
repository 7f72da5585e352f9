#pragma once
/// Configuration of the offline pipeline (deploy/config/offline.yaml documents every key), and
/// what the services and tools derive from it per step length.

#include <filesystem>
#include <map>
#include <string>

#include "triprtd/common/result.h"
#include "triprtd/gait/gait_analysis.h"
#include "triprtd/gait/gait_design.h"
#include "triprtd/planner/step_safety.h"
#include "triprtd/stumble/recovery_library.h"
#include "triprtd/stumble/stumble_fits.h"
#include "triprtd/targetset/target_set.h"
#include "triprtd/tracking/knee_tracker.h"

namespace triprtd::config {

/// One way of catching the toe (stumbles.scenarios.<name>): the catch model, the human's
/// recovery and the contact physics it is judged under.
struct StumbleScenario {
  std::string name;
  /// At the shortest and the longest step length; ToeCatchFor interpolates between them
  /// linearly in step length (the paper hand-picked its recoveries at the two ends and
  /// interpolated, Sec. III-B). A key given as one number is the same at both.
  stumble::ToeCatchConfig shortest, longest;
  double friction_utilisation = 0.9;  ///< [-], (0, 1]
  bool strict_contact = true;
  stumble::FitSettings fits;  ///< how the eq. (9) fits weigh the heel strike
};

struct OfflineConfig {
  std::filesystem::path file;  ///< the config file itself
  std::string text;            ///< its content
  /// Each top-level section re-emitted by yaml-cpp (comments and layout dropped): a stage
  /// hashes only the sections it reads, so editing `stumbles:` does not re-solve the gaits.
  std::map<std::string, std::string> section_text;
  std::filesystem::path params_file;
  std::string parameter_set = "rabbit";
  std::filesystem::path seed_simulation;
  double step_length_min = 0.30, step_length_max = 0.55;
  int step_length_count = 10;
  gait::GaitDesign design;  ///< step_length is set per gait
  gait::AnalysisSettings analysis;

  // ---- stumbles ----
  /// The scenarios (stumbles.scenarios), by name; `scenario` names the one the bundle is
  /// built on, and toe_catch, the two ends and stumble_run below are its.
  std::map<std::string, StumbleScenario> scenarios;
  std::string scenario = "obstacle";
  /// The selected scenario: its toe catch at the shortest step length (ToeCatchFor gives
  /// any other) and the scenario itself.
  stumble::ToeCatchConfig toe_catch;
  StumbleScenario selected;
  stumble::StumbleRunSettings stumble_run;
  stumble::FitSettings fits;
  stumble::KneeSearchSettings knee_search;

  // ---- target sets ----
  targetset::TargetSetSettings target_sets;
  double knee_tick = 1e-3;  ///< [s]; 0 = continuous tracking
};

/// The toe-catch config of step length L within [L_min, L_max], in the bundle's scenario or
/// in another of the config's.
stumble::ToeCatchConfig ToeCatchFor(const OfflineConfig& config, double step_length);
stumble::ToeCatchConfig ToeCatchFor(const OfflineConfig& config, const StumbleScenario& scenario,
                                    double step_length);
/// The trip's obstacle at each step length (the planner's clearance of the face:
/// planner/step_safety.h) — the face's height above the toe, and the lift's duration
/// (lift_time_fraction of the gait's step time; `gaits` indexed by fit.gait_index); empty when
/// the scenario's trip has no obstacle. Throws ContractViolation for a gait index outside
/// `gaits`.
std::vector<planner::ObstacleGeometry> TripObstacles(
    const OfflineConfig& config, const std::vector<stumble::StepLengthFit>& fits,
    const std::vector<gait::Gait>& gaits);
/// The config with `name` as its scenario (the comparison of scenarios on the same gaits); the
/// stumbles section's text (what the stages hash) records the choice. An error names the
/// scenarios the config has.
Result<OfflineConfig> WithScenario(const OfflineConfig& config, const std::string& name);
/// How trials (and the target sets' stumble-step check) track the planned knee at this step
/// length: the toe catch's knee gains and torque limit, sampled at targetsets.knee_tick.
tracking::KneeTrackingSettings KneeTrackingFor(const OfflineConfig& config, double step_length);

/// Loads and checks the file; errors name the file, line and key.
Result<OfflineConfig> LoadOfflineConfig(const std::filesystem::path& file);

}  // namespace triprtd::config
