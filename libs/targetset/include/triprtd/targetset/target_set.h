#pragma once
/// The target set X_T of one step length (the paper's Sec. III-C): sample (k_h, k_p) on a grid,
/// evaluate the fitted trajectories to τ = 1, walk on from there with the nominal controller
/// on the full model (impact, then ≥ 10 steps), label each sample, and take the CGAL convex
/// hull of the successes in (p_sw,x − p_com,x, v_com,x per unit τ); failures inside the hull
/// are cut out (Shrink), so none remains inside.
///
/// The fitted state at τ = 1 need not have the swing foot exactly on the ground (the fit's
/// heel-strike error). For the walk-on simulation it is put on the guard by moving the swing
/// knee alone (Newton on the foot height, a few mrad); the X_T coordinates are those of the
/// fit itself, exactly what the reachable sets (eq. 11) enclose.

#include <string>
#include <vector>

#include "triprtd/gait/gait.h"
#include "triprtd/gait/phase_controller.h"
#include "triprtd/stumble/stumble_fits.h"
#include "triprtd/stumble/toe_catch.h"
#include "triprtd/targetset/polygon_set.h"
#include "triprtd/tracking/knee_tracker.h"

namespace triprtd::targetset {

/// (p_sw,x − p_com,x [m], v_com,x per unit τ [m]) at configuration q with dq/dτ.
Point2 TargetCoordinates(const biped::BipedModel& model, const biped::Vec5& q,
                         const biped::Vec5& dq_dtau, bool prosthesis_in_stance);

struct TargetSetSettings {
  int grid = 21;  ///< samples per axis of (k_h, k_p), >= 2
  /// The grid spans [−k_extension, 1 + k_extension] on both axes, extrapolating the fits
  /// (affine in k). The paper's X_T, sampled on [0, 1]², has the reach of the edge K̄h on its
  /// boundary, so any over-approximation leaves it (its Sec. V: "infeasible stumbles occurred
  /// at the lowest and highest K̄h"). Labelled states beyond the edges are walk-on trials like
  /// any other (Def. 7 asks only that X_T lie in the basin), so they let X_T reach past the
  /// edge reach without claiming anything unverified. In [0, 0.5].
  double k_extension = 0.0;
  int steps_after = 10;                 ///< nominal steps walked after the impact
  double convergence_tolerance = 0.02;  ///< as for the library trials (StumbleOutcome)
  double shrink_margin = 1e-6;          ///< failures end at least this far outside
  gait::PhaseControllerConfig nominal;
  double rel_tol = 1e-8, abs_tol = 1e-8;
  /// Also require the stumble step itself to recover: the library's human toward k_h with the
  /// prosthetic knee tracking q̃_p(τ; k_p) (tracking::TrackedKneeStumble, with `knee`), timed by the
  /// middle of every one of `subintervals` K_h subintervals that holds k_h — as the planner's
  /// trials will be. A slip during the step is invisible at heel strike, so without this X_T can
  /// hold points whose plan slips before it lands (measured: 5 unsound plans of 85 in the
  /// experiment). Only samples with k_h and k_p in [0, 1] have a stumble step (no human and no
  /// planned knee exist beyond): extrapolated samples are judged by their walk-on alone.
  bool check_stumble_step = false;
  int subintervals = 10;
  stumble::ToeCatchConfig toe_catch;        ///< of this step length
  tracking::KneeTrackingSettings knee;      ///< how the planned knee is tracked (the trials' way)
  stumble::StumbleRunSettings stumble_run;  ///< judged at the full μ
  /// Throws ContractViolation naming the bad field.
  void Validate() const;
};

struct LabelledSample {
  double k_h = 0, k_p = 0;
  Point2 point = Point2::Zero();
  bool success = false;
  std::string failure;         ///< why not (empty on success)
  double knee_correction = 0;  ///< swing-knee change that put the foot on the ground [rad]
};

struct TargetSet {
  int gait_index = 0;
  double step_length = 0;
  std::vector<LabelledSample> samples;
  ConvexPolygon hull;    ///< of the successes
  ConvexPolygon target;  ///< X_T: the hull with failures cut out
  ShrinkReport shrink;
  int successes = 0;
};

/// Labels one sample. Throws ContractViolation for k outside [−k_extension, 1 + k_extension].
LabelledSample LabelSample(const biped::BipedModel& model, const gait::Gait& gait,
                           const stumble::StepLengthFit& fit, double k_h, double k_p,
                           const TargetSetSettings& settings);

/// Labels the grid and builds X_T; fails if fewer than three successes span an area.
/// `progress(done, total)` is called after each row of the grid.
Result<TargetSet> BuildTargetSet(const biped::BipedModel& model, const gait::Gait& gait,
                                 const stumble::StepLengthFit& fit,
                                 const TargetSetSettings& settings,
                                 const std::function<void(int, int)>& progress = {});

}  // namespace triprtd::targetset
