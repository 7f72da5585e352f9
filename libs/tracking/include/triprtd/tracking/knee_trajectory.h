#pragma once
/// The prosthetic knee's planned trajectory q̃_p(τ; k_p) of the eq. (9) fits, re-parameterised
/// by the phase θ so it can be tracked on the robot (the paper's eq. 8 is written in time; a
/// tracker does not know when the human will land, but it measures θ). Timed by k_h_model:
/// the prosthesis does not know the human's k_h — the experiment uses the middle of K̄h.
///
/// The trajectory starts from an onset q0 (the paper's q̃_p(τ) = q0_p + Δq̃_p(τ), the one the
/// reachable set is composed from): the fit's own onset unless anchored at the measured one
/// (AnchoredAt: the knee reference starts at the measured knee angle, and τ is read from θ
/// relative to the measured onset's θ, as θ is linear in q). At the fit's onset both are the
/// same numbers.

#include "triprtd/biped/state.h"
#include "triprtd/stumble/stumble_fits.h"

namespace triprtd::tracking {

struct KneeReference {
  double q = 0;     ///< q_p,ref [rad]
  double rate = 0;  ///< q̇_p,ref [rad/s], from dq̃/dτ · dτ/dθ · θ̇ (0 at and past τ = 1)
  double tau = 0;   ///< the stumble-normalised time at this θ, [0, 1]
};

class KneeTrajectory {
 public:
  /// `fit` must outlive this. Throws ContractViolation for k_h_model or k_p outside [0, 1].
  KneeTrajectory(const stumble::StepLengthFit& fit, double k_h_model, double k_p);
  /// The same trajectory from the onset configuration q0 (the state at the catch). Throws
  /// ContractViolation for a non-finite q0.
  KneeTrajectory AnchoredAt(const biped::Vec5& q0) const;
  KneeReference At(const biped::BipedState& x) const;
  /// The reference at τ with the fit's own time scale (for envelope checks before tracking).
  KneeReference AtTau(double tau) const;
  double k_p() const { return k_p_; }
  double k_h_model() const { return k_h_model_; }

 private:
  const stumble::StepLengthFit* fit_;  // a pointer, so the trajectory can be anchored (copied)
  double k_h_model_, k_p_;
  double onset_knee_;         // q0_p [rad]
  double theta_shift_ = 0.0;  // θ(q0) − θ(the fit's onset) [rad]
};

}  // namespace triprtd::tracking
