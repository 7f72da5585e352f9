#pragma once
/// Perturbed onset states (DESIGN.md §7, "beyond the paper"): the stumble step starts from the
/// gait's fixed point perturbed and walked a few nominal steps, so the catch happens off the
/// nominal orbit and the planner is given the onset state measured there.

#include "triprtd/biped/model.h"
#include "triprtd/common/result.h"
#include "triprtd/common/rng.h"
#include "triprtd/gait/gait.h"
#include "triprtd/stumble/toe_catch.h"

namespace triprtd::experiment {

struct OnsetPerturbation {
  double angle = 0.0175;   ///< each angle of the fixed point offset uniformly in ±this [rad] (1°)
  double velocity = 0.05;  ///< each velocity scaled by 1 + a draw uniform in ±this [-]
  int steps_before = 2;    ///< nominal steps walked before the stumble step, even, >= 0
  /// The catch's phase s moved by a draw uniform in ±this [-] (the obstacle met earlier or
  /// later: 0.6 ± 0.02 spans [0.58, 0.62], before the release at 0.65), in [0, 0.5).
  double phase = 0.02;
  /// Throws ContractViolation naming the bad field.
  void Validate() const;
};

/// The toe catch with its onset phase moved by `shift` (the obstacle placed where the toe is
/// then). Throws ContractViolation if the onset is no longer before the release.
stumble::ToeCatchConfig ShiftedCatch(stumble::ToeCatchConfig catch_config, double shift);

/// The state the stumble step starts from: the gait's fixed point with its angles and
/// velocities perturbed (draws from `rng`), the swing foot lifted back to the ground by the
/// swing knee where the perturbation put it below (a state the walk could not start from),
/// then `steps_before` steps walked under the nominal phase controller (`nominal`, with the
/// contact physics of `run`). Fails, saying why, if the walk falls.
Result<biped::BipedState> PerturbedStart(const biped::BipedModel& model, const gait::Gait& gait,
                                         const gait::PhaseControllerConfig& nominal,
                                         const OnsetPerturbation& perturbation,
                                         const stumble::StumbleRunSettings& run, Rng* rng);

}  // namespace triprtd::experiment
