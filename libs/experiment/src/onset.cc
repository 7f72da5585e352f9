#include "triprtd/experiment/onset.h"

#include <cmath>

#include "triprtd/biped/hybrid_simulator.h"
#include "triprtd/common/check.h"
#include "triprtd/gait/phase_controller.h"

namespace triprtd::experiment {

void OnsetPerturbation::Validate() const {
  TRIPRTD_THROW_UNLESS(std::isfinite(angle) && angle >= 0 && angle < 0.2,
                       "OnsetPerturbation.angle must be in [0, 0.2) rad, got " << angle);
  TRIPRTD_THROW_UNLESS(std::isfinite(velocity) && velocity >= 0 && velocity < 1,
                       "OnsetPerturbation.velocity must be in [0, 1), got " << velocity);
  TRIPRTD_THROW_UNLESS(std::isfinite(phase) && phase >= 0 && phase < 0.5,
                       "OnsetPerturbation.phase must be in [0, 0.5), got " << phase);
  TRIPRTD_THROW_UNLESS(steps_before >= 0 && steps_before % 2 == 0,
                       "OnsetPerturbation.steps_before must be even and >= 0 (the prosthesis "
                       "is in stance at the catch), got "
                           << steps_before);
}

stumble::ToeCatchConfig ShiftedCatch(stumble::ToeCatchConfig c, double shift) {
  c.onset_phase += shift;
  TRIPRTD_THROW_UNLESS(c.onset_phase > 0.0 && c.onset_phase < c.release_phase,
                       "ShiftedCatch: the onset phase "
                           << c.onset_phase << " is not in (0, release_phase " << c.release_phase
                           << ")");
  return c;
}

Result<biped::BipedState> PerturbedStart(const biped::BipedModel& model, const gait::Gait& gait,
                                         const gait::PhaseControllerConfig& nominal,
                                         const OnsetPerturbation& p,
                                         const stumble::StumbleRunSettings& run, Rng* rng) {
  p.Validate();
  biped::BipedState x = gait.FixedPoint();
  x.prosthesis_in_stance = true;
  for (int j = 0; j < biped::kNq; ++j) {
    x.q[j] += UniformScalar(rng, -p.angle, p.angle);
    x.qd[j] *= 1.0 + UniformScalar(rng, -p.velocity, p.velocity);
  }
  // Newton on the swing knee for the swing foot's height, only if it went below the ground.
  for (int iteration = 0; iteration < 20; ++iteration) {
    const double height = model.Position(biped::Point::kSwingFoot, x.q, true).y();
    if (height >= 0.0) break;
    const double slope = model.Jacobian(biped::Point::kSwingFoot, x.q, true)(1, biped::kSwingKnee);
    if (std::abs(slope) < 1e-9) return Fail("perturbed start: the swing foot cannot be lifted");
    x.q[biped::kSwingKnee] += (1e-6 - height) / slope;
  }
  if (p.steps_before == 0) return x;
  gait::PhaseController controller(gait, nominal);
  stumble::StumbleRunSettings walk_settings = run;
  walk_settings.sample_interval = 0.0;  // only the end state is wanted
  const biped::SimulatorConfig sim =
      stumble::SimulatorConfigFor(gait, walk_settings, p.steps_before);
  const biped::SimulationResult walk = biped::Simulate(model, x, &controller, sim);
  if (walk.fell()) {
    return Fail("perturbed start: the walk before the stumble fell (" +
                std::string(biped::ToString(walk.fall_reason)) + ": " + walk.fall_detail + ")");
  }
  if (walk.status != biped::SimulationResult::Status::kCompletedSteps)
    return Fail("perturbed start: the walk before the stumble did not complete its steps");
  biped::BipedState start = walk.final_state;
  TRIPRTD_THROW_UNLESS(start.prosthesis_in_stance,
                       "PerturbedStart: after an even number of steps the prosthesis must be in "
                       "stance");
  return start;
}

}  // namespace triprtd::experiment
