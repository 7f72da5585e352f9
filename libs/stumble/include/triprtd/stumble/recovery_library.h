#pragma once
/// The library of stumble recoveries: per step length, final configurations k_j = j/(n−1),
/// each with a prosthetic stance-knee plan under which the model recovers.
///
/// How the knee plans are found (the paper hand-picked the extremes and interpolated; this
/// does the same by search):
///  1. For every k_j, simulate the stumble under every plan on a square grid of
///     (v_during, v_after) and mark which recover.
///  2. Give every cell a robustness: its Chebyshev distance, in cells, to the nearest plan
///     that did not recover (0 for those that did not).
///  3. Choose one plan a for k = 0 and one b for k = 1 so that the interpolated plans
///     (1 − k_j) a + k_j b land, at every k_j, in cells of the largest least robustness;
///     among those, the pair farthest apart (then the slowest): the widest family of knee
///     behaviours that is still robust, so k_p gives the planner real authority. The knee
///     plan is then affine in k, which is what the eq. (9) fits in k assume.
///  4. Simulate every k_j with its exact interpolated plan. Where one does not recover (the
///     grid is finite), that k_j takes its own most robust grid plan instead, marked so.

#include <functional>
#include <vector>

#include "triprtd/stumble/toe_catch.h"

namespace triprtd::stumble {

struct KneeSearchSettings {
  double velocity_min = -3.0, velocity_max = 3.0;  ///< grid bounds for both speeds [rad/s]
  int grid = 25;                                   ///< cells per axis, >= 2
  int configurations = 10;                         ///< final configurations per step length
  /// Throws ContractViolation naming the bad field.
  void Validate() const;
};

struct RecoveryTrial {
  double k = 0;
  KneeVelocityPlan knee;
  bool interpolated = true;  ///< from the k = 0/1 interpolation (else searched alone)
  int robustness = 0;        ///< grid cells to the nearest failing plan, at this k
  StumbleOutcome outcome;    ///< under the plan (samples of the stumble step kept)
  StumbleOutcome nominal;    ///< the same stumble, nominal phase-based knee
};

struct StepLengthRecoveries {
  int gait_index = 0;
  double step_length = 0;             ///< the gait's [m]
  KneeVelocityPlan plan_k0, plan_k1;  ///< the interpolation endpoints
  int least_robustness = 0;           ///< over the k_j at the chosen endpoints (0: none worked)
  int grid_recovering = 0;            ///< grid plans that recovered, summed over the k_j
  int grid_plans = 0;                 ///< grid plans simulated
  std::vector<RecoveryTrial> trials;
};

/// Runs the search for one gait; `progress(done, total)` is called after every k_j grid.
StepLengthRecoveries BuildRecoveries(const biped::BipedModel& model, const gait::Gait& gait,
                                     int gait_index, const ToeCatchConfig& config,
                                     const StumbleRunSettings& run,
                                     const KneeSearchSettings& search,
                                     const std::function<void(int, int)>& progress = {});

/// Keeps only the stumble step of a trial's samples (onset to heel strike), with the onset
/// and pre-impact states as exact end points; the rest of the run is dropped to save space.
void TrimToStumbleStep(StumbleOutcome* outcome);

}  // namespace triprtd::stumble
