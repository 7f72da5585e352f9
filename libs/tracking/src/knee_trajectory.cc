#include "triprtd/tracking/knee_trajectory.h"

#include <cmath>

#include "triprtd/biped/phase.h"
#include "triprtd/common/check.h"

namespace triprtd::tracking {

KneeTrajectory::KneeTrajectory(const stumble::StepLengthFit& fit, double k_h_model, double k_p)
    : fit_(fit), k_h_model_(k_h_model), k_p_(k_p) {
  for (double k : {k_h_model, k_p}) {
    TRIPRTD_THROW_UNLESS(std::isfinite(k) && k >= 0.0 && k <= 1.0,
                         "KneeTrajectory: k must be in [0, 1], got " << k);
  }
}

KneeReference KneeTrajectory::At(const biped::BipedState& x) const {
  KneeReference r;
  r.tau = fit_.TauAtPhase(biped::Phase(x.q), k_h_model_, k_p_);
  const biped::Vec5 v = fit_.VelocityPerTau(r.tau, k_h_model_, k_p_);
  // θ = −(q_h1 + q_h2 + q_p/2) (DESIGN.md §2), so dθ/dτ along the fit is:
  const double dtheta_dtau =
      -(v[biped::kTorso] + v[biped::kStanceHip] + 0.5 * v[biped::kStanceKnee]);
  r.rate = r.tau < 1.0 && std::abs(dtheta_dtau) > 1e-9
               ? v[biped::kStanceKnee] / dtheta_dtau * biped::PhaseRate(x.qd)
               : 0.0;
  r.q = fit_.onset_state.q[biped::kStanceKnee] +
        fit_.Offset(r.tau, k_h_model_, k_p_)[biped::kStanceKnee];
  return r;
}

KneeReference KneeTrajectory::AtTau(double tau) const {
  KneeReference r;
  r.tau = tau;
  r.q = fit_.onset_state.q[biped::kStanceKnee] +
        fit_.Offset(tau, k_h_model_, k_p_)[biped::kStanceKnee];
  r.rate = fit_.VelocityPerTau(tau, k_h_model_, k_p_)[biped::kStanceKnee] *
           fit_.TauRate(tau, k_h_model_);
  return r;
}

}  // namespace triprtd::tracking
