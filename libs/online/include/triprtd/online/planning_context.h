#pragma once
/// Everything a planner worker needs, loaded once at start-up: the biped model, the trajectory
/// fits of every step length, the target sets X_T, and the heel-strike reachable sets built on
/// them (from the bundle's reach.json when it has one, else from the fits).
///
/// The biped parameters come from the caller: they are loaded from the program's config
/// (tools/offline's OfflineConfig names the params file), which a library does not read.

#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include "triprtd/biped/model.h"
#include "triprtd/biped/params.h"
#include "triprtd/common/result.h"
#include "triprtd/planner/step_safety.h"
#include "triprtd/reach/heel_strike_set.h"
#include "triprtd/stumble/stumble_fits.h"
#include "triprtd/targetset/target_set.h"
#include "triprtd/tracking/knee_tracker.h"

namespace triprtd::online {

inline constexpr const char* kDefaultBundleDir = "out/bundle";

class PlanningContext {
 public:
  /// Reads `bundle_dir`/manifest.json, verifies and loads fits.json and targetsets.json, and
  /// reach.json if the manifest lists it or the file exists (then it must verify). Errors name
  /// the file and what is wrong (missing, checksum, format, step lengths that disagree).
  /// `subintervals` sets the uniform K̄ grid of the reach table when there is no reach.json.
  static Result<PlanningContext> Load(const std::filesystem::path& bundle_dir,
                                      const biped::BipedParams& params, int subintervals = 10);

  /// From parts already in memory (tests, tools). Throws ContractViolation if the parameters
  /// are invalid or the fits and target sets disagree in count or step length.
  static PlanningContext FromParts(const biped::BipedParams& params,
                                   std::vector<stumble::StepLengthFit> fits,
                                   std::vector<targetset::TargetSet> target_sets,
                                   int subintervals = 10);

  const biped::BipedModel& model() const { return *model_; }
  const std::vector<stumble::StepLengthFit>& fits() const { return fits_; }
  const std::vector<targetset::TargetSet>& target_sets() const { return target_sets_; }
  /// X_T of step length `step` (must be in [0, step_lengths())).
  const targetset::ConvexPolygon& target(int step) const { return target_sets_.at(step).target; }
  const reach::HeelStrikeReach& reach() const { return *reach_; }
  int step_lengths() const { return static_cast<int>(fits_.size()); }
  /// True when the reach table came from the bundle's reach.json.
  bool reach_from_bundle() const { return reach_from_bundle_; }
  /// The constraints over the whole step (planner/step_safety.h): the tracker's default
  /// envelope and no obstacle until ConfigureSafety says otherwise.
  const planner::StepSafety& safety() const { return *safety_; }
  /// The knee limits (the tracker's envelope) and the trip's obstacle, one per step length
  /// or none. Fails naming the field for bad limits, obstacles or settings.
  Result<void> ConfigureSafety(const tracking::KneeEnvelope& limits,
                               std::vector<planner::ObstacleGeometry> obstacles,
                               const planner::StepSafetySettings& settings = {});

 private:
  PlanningContext(const biped::BipedParams& params, std::vector<stumble::StepLengthFit> fits,
                  std::vector<targetset::TargetSet> target_sets,
                  std::optional<reach::ReachTable> table, int subintervals);

  // Behind pointers so a moved context keeps the address HeelStrikeReach refers to.
  std::unique_ptr<const biped::BipedModel> model_;
  std::vector<stumble::StepLengthFit> fits_;
  std::vector<targetset::TargetSet> target_sets_;
  std::unique_ptr<const reach::HeelStrikeReach> reach_;
  std::unique_ptr<const planner::StepSafety> safety_;
  bool reach_from_bundle_ = false;
};

}  // namespace triprtd::online
