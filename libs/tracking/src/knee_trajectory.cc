#include "triprtd/tracking/knee_trajectory.h"

#include <cmath>

#include "triprtd/biped/phase.h"
#include "triprtd/common/check.h"

namespace triprtd::tracking {

KneeTrajectory::KneeTrajectory(const stumble::StepLengthFit& fit, double k_h_model, double k_p)
    : fit_(&fit),
      k_h_model_(k_h_model),
      k_p_(k_p),
      onset_knee_(fit.onset_state.q[biped::kStanceKnee]) {
  for (double k : {k_h_model, k_p}) {
    TRIPRTD_THROW_UNLESS(std::isfinite(k) && k >= 0.0 && k <= 1.0,
                         "KneeTrajectory: k must be in [0, 1], got " << k);
  }
}

KneeTrajectory KneeTrajectory::AnchoredAt(const biped::Vec5& q0) const {
  TRIPRTD_THROW_UNLESS(q0.allFinite(), "KneeTrajectory::AnchoredAt: q0 must be finite");
  KneeTrajectory out = *this;
  out.onset_knee_ = q0[biped::kStanceKnee];
  out.theta_shift_ = biped::Phase(q0) - biped::Phase(fit_->onset_state.q);
  return out;
}

KneeReference KneeTrajectory::At(const biped::BipedState& x) const {
  KneeReference r;
  r.tau = fit_->TauAtPhase(biped::Phase(x.q) - theta_shift_, k_h_model_, k_p_);
  const biped::Vec5 v = fit_->VelocityPerTau(r.tau, k_h_model_, k_p_);
  // θ = −(q_h1 + q_h2 + q_p/2) (DESIGN.md §2), so dθ/dτ along the fit is:
  const double dtheta_dtau =
      -(v[biped::kTorso] + v[biped::kStanceHip] + 0.5 * v[biped::kStanceKnee]);
  r.rate = r.tau < 1.0 && std::abs(dtheta_dtau) > 1e-9
               ? v[biped::kStanceKnee] / dtheta_dtau * biped::PhaseRate(x.qd)
               : 0.0;
  r.q = onset_knee_ + fit_->Offset(r.tau, k_h_model_, k_p_)[biped::kStanceKnee];
  return r;
}

KneeReference KneeTrajectory::AtTau(double tau) const {
  KneeReference r;
  r.tau = tau;
  r.q = onset_knee_ + fit_->Offset(tau, k_h_model_, k_p_)[biped::kStanceKnee];
  r.rate = fit_->VelocityPerTau(tau, k_h_model_, k_p_)[biped::kStanceKnee] *
           fit_->TauRate(tau, k_h_model_);
  return r;
}

}  // namespace triprtd::tracking
