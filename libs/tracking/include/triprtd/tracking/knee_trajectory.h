#pragma once
/// The prosthetic knee's planned trajectory q̃_p(τ; k_p) of the eq. (9) fits, re-parameterised
/// by the phase θ so it can be tracked on the robot (the paper's eq. 8 is written in time; a
/// tracker does not know when the human will land, but it measures θ). Timed by k_h_model:
/// the prosthesis does not know the human's k_h — the experiment uses the middle of K̄h.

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
  KneeReference At(const biped::BipedState& x) const;
  /// The reference at τ with the fit's own time scale (for envelope checks before tracking).
  KneeReference AtTau(double tau) const;
  double k_p() const { return k_p_; }
  double k_h_model() const { return k_h_model_; }

 private:
  const stumble::StepLengthFit& fit_;
  double k_h_model_, k_p_;
};

}  // namespace triprtd::tracking
