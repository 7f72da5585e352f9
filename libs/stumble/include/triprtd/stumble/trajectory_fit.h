#pragma once
/// Parameterised stumble-recovery trajectories (the paper's eq. 9).
///
/// Time during and after the stumble is normalised to τ: τ ∈ [0, 0.5] from stumble onset to
/// the end of the toe catch, τ ∈ (0.5, 1] from there to heel strike. Per joint, the velocity
/// per unit τ is a polynomial of degree 4 in τ plus a term linear in the trajectory
/// parameter k ∈ [0, 1], on each piece:
///   q̇ᴺ(τ; k) = a₁ + a₂ k + a₃ τ + a₄ τ² + a₅ τ³ + a₆ τ⁴      (τ ∈ [0, 0.5])
///   q̇ᴺ(τ; k) = b₁ + b₂ k + b₃ τ + b₄ τ² + b₅ τ³ + b₆ τ⁴      (τ ∈ (0.5, 1])
/// Positions are relative to the stumble onset, q̃(0; k) = 0, and continuous at τ = 0.5, so
/// q̃(τ; k) = P(τ) + k Q(τ) is affine in k — the property the reachable sets rely on.

#include <array>
#include <vector>

#include <Eigen/Core>

#include "triprtd/common/result.h"

namespace triprtd::stumble {

inline constexpr double kStumbleEnd = 0.5;  ///< τ at the end of the toe catch
inline constexpr int kFitCoefficients = 6;  ///< per piece: 1, k, τ, τ², τ³, τ⁴

/// One joint's fitted velocity polynomials.
struct JointVelocityFit {
  Eigen::Matrix<double, kFitCoefficients, 1> during =
      Eigen::Matrix<double, kFitCoefficients, 1>::Zero();
  Eigen::Matrix<double, kFitCoefficients, 1> after =
      Eigen::Matrix<double, kFitCoefficients, 1>::Zero();

  /// q̇ᴺ(τ; k) [rad per unit τ]. Throws ContractViolation for τ ∉ [0, 1] or k ∉ [−0.5, 1.5] (k
  /// beyond [0, 1] extrapolates).
  double Velocity(double tau, double k) const;
  /// q̃(τ; k) − q̃(0; k) [rad], the exact integral of Velocity.
  double Position(double tau, double k) const;
  /// The affine split q̃(τ; k) = P(τ) + k Q(τ): returns (P, Q).
  std::array<double, 2> PositionAffine(double tau) const;
};

/// A sample of one recorded trial: normalised time, parameter and velocity per unit τ.
struct VelocitySample {
  double tau = 0;
  double k = 0;
  double velocity = 0;  ///< dq/dτ [rad]
  double weight = 1;    ///< its weight in the least squares, > 0
};

/// A trial's whole displacement: ∫₀¹ q̇ᴺ(τ; k) dτ = q(heel strike) − q(onset) [rad].
struct DisplacementSample {
  double k = 0;
  double displacement = 0;
  double weight = 1;  ///< > 0
};

/// Weighted least-squares fit of eq. (9) to velocity samples from several trials, and to
/// their displacements if given (both pieces in one solve, Eigen's QR): weighting the τ = 1
/// samples and the displacements fits the heel-strike state that the reachable sets use.
/// Fails if either piece has fewer samples than coefficients, the samples do not span two
/// values of k, or a sample is non-finite, outside τ, k ∈ [0, 1], or not of positive weight.
Result<JointVelocityFit> FitJointVelocity(
    const std::vector<VelocitySample>& samples,
    const std::vector<DisplacementSample>& displacements = {});

/// Maps a piece of physical time to τ: t ∈ [t_onset, t_catch_end] ↦ [0, 0.5],
/// (t_catch_end, t_strike] ↦ (0.5, 1].
struct TimeNormalisation {
  double t_onset = 0, t_catch_end = 0, t_strike = 0;  ///< [s]
  double Tau(double t) const;
  double Time(double tau) const;
  /// dτ/dt on the piece containing τ [1/s]: dq/dt = (dq/dτ)·(dτ/dt).
  double TauRate(double tau) const;
  /// Throws ContractViolation unless t_onset < t_catch_end < t_strike.
  void Validate() const;
};

}  // namespace triprtd::stumble
