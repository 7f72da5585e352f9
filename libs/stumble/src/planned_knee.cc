#include "triprtd/stumble/planned_knee.h"

#include <cmath>

#include "triprtd/biped/phase.h"
#include "triprtd/common/check.h"

namespace triprtd::stumble {

StumbleSpec PlannedKneeStumble(const StepLengthFit& fit, double k_h, double k_h_model, double k_p) {
  for (double k : {k_h, k_h_model, k_p}) {
    TRIPRTD_THROW_UNLESS(std::isfinite(k) && k >= 0.0 && k <= 1.0, "PlannedKneeStumble: k must be in [0, 1], got " << k);
  }
  return StumbleSpec::Tracking(k_h, [&fit, k_h_model, k_p](double, const biped::BipedState& x, double* rate) {
    const double tau = fit.TauAtPhase(biped::Phase(x.q), k_h_model, k_p);
    const biped::Vec5 v = fit.VelocityPerTau(tau, k_h_model, k_p);
    const double dtheta_dtau = -(v[biped::kTorso] + v[biped::kStanceHip] + 0.5 * v[biped::kStanceKnee]);
    *rate = tau < 1.0 && std::abs(dtheta_dtau) > 1e-9
                ? v[biped::kStanceKnee] / dtheta_dtau * biped::PhaseRate(x.qd)
                : 0.0;
    return fit.onset_state.q[biped::kStanceKnee] + fit.Offset(tau, k_h_model, k_p)[biped::kStanceKnee];
  });
}

}  // namespace triprtd::stumble
