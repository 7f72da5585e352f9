#pragma once
/// Per step length, the eq. (9) fits of all five joints from the recovery library, the time
/// scales that convert τ back to seconds, and their quality on held-out trials.
///
/// Joints q_h1..q_h4 (torso, stance hip, swing hip, swing knee) belong to the human and are
/// evaluated at k_h; q_p1 (the prosthetic stance knee) at k_p. Every trial starts from the same
/// onset state q0 (before the catch each trial walks the same gait), so q(τ) = q0 + q̃(τ; k).
/// Durations of the catch and of the rest of the step are fitted affine in k_h (the human sets
/// the timing); dq/dt = (dq/dτ)·(dτ/dt) on each piece.

#include <array>
#include <vector>

#include "triprtd/biped/model.h"
#include "triprtd/common/result.h"
#include "triprtd/stumble/recovery_library.h"
#include "triprtd/stumble/trajectory_fit.h"

namespace triprtd::stumble {

inline constexpr int kFitEvery = 3;  ///< trials 0, 3, 6, 9 are fitted; the rest are held out

struct AffineInK {
  double c0 = 0, c1 = 0;
  double operator()(double k) const { return c0 + c1 * k; }
};

struct StepLengthFit {
  int gait_index = 0;
  double step_length = 0;         ///< the gait's [m]
  biped::BipedState onset_state;  ///< q0 and q̇0 at the catch
  std::array<JointVelocityFit, biped::kNq> joints;
  AffineInK catch_duration, after_duration;  ///< [s] against k_h
  std::vector<int> fit_trials, held_out_trials;

  // ---- quality ----
  std::array<double, biped::kNq> held_out_rms{};  ///< RMS of dq/dτ error [rad per unit τ]
  std::array<double, biped::kNq> fit_rms{};       ///< the same on the fitted trials
  /// |swing-foot position at τ = 1 of the fit − the simulated heel strike| per trial [m].
  std::vector<double> heel_strike_error;
  double duration_rms = 0;  ///< RMS of the fitted durations against the trials' [s]

  /// q̃(τ; k_h, k_p) [rad] and dq̃/dτ. Throw ContractViolation outside [0, 1].
  biped::Vec5 Offset(double tau, double k_h, double k_p) const;
  biped::Vec5 VelocityPerTau(double tau, double k_h, double k_p) const;
  /// dτ/dt at τ for the human's k_h [1/s].
  double TauRate(double tau, double k_h) const;
  /// Seconds since the catch at τ.
  double TimeAt(double tau, double k_h) const;
  /// The state q0 + q̃, (dq̃/dτ)(dτ/dt) at τ.
  biped::BipedState StateAt(double tau, double k_h, double k_p) const;
  /// The τ at which the fitted trajectory's phase θ equals `theta` (bisection; θ is checked to
  /// increase over [0, 1] on the way), clamped to [0, 1] — how a θ-parameterised tracker
  /// follows the trajectory.
  double TauAtPhase(double theta, double k_h, double k_p) const;
};

struct FitSettings {
  /// Weight of each fitted trial's heel-strike state — its τ = 1 velocity sample and its
  /// displacement since onset — as a multiple of the number of samples in its second piece,
  /// >= 0; 0: an unweighted fit of the velocities alone. The reachable and target sets use
  /// the fit at τ = 1 only; a velocity that changes fast just before the strike (the obstacle
  /// trip's) is missed by the unweighted degree-4 fit.
  double heel_strike_weight = 0.0;
};

/// Fits one step length's trials. Fails (naming the trial) if a fitted trial did not recover
/// or has too few samples, or if fewer than two fit trials exist; throws ContractViolation
/// for a negative weight.
Result<StepLengthFit> FitStepLength(const biped::BipedModel& model,
                                    const StepLengthRecoveries& recoveries,
                                    const FitSettings& settings = {});

}  // namespace triprtd::stumble
