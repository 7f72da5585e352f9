#pragma once
/// A periodic walking gait as hybrid-zero-dynamics virtual constraints (Westervelt, Grizzle
/// et al., "Feedback Control of Dynamic Bipedal Robot Locomotion", ch. 5–6).
///
/// The actuated coordinates q_a = (q_h2, q_h3, q_h4, q_p1) follow Bézier polynomials of the
/// normalised phase s = (θ − θ⁺)/(θ⁻ − θ⁺); the torso follows from θ = −q_h1 − q_h2 − q_p1/2.
/// On these constraints the motion is one-dimensional; ζ = θ̇²/2 obeys a linear ODE in θ.

#include <vector>

#include <Eigen/Core>

#include "triprtd/biped/state.h"

namespace triprtd::gait {

inline constexpr int kBezierDegree = 5;
using Alpha = Eigen::Matrix<double, 4, kBezierDegree + 1>;  ///< rows: q_h2, q_h3, q_h4, q_p1

/// The desired posture and its phase derivatives at one phase value.
struct GaitReference {
  double s = 0;             ///< normalised phase [-]
  biped::Vec5 q;            ///< q_d(θ) [rad]
  biped::Vec5 dq_dtheta;    ///< dq_d/dθ [rad/rad]
  biped::Vec5 d2q_dtheta2;  ///< d²q_d/dθ² [rad/rad²]
};

struct Gait {
  double step_length = 0;  ///< [m]
  Alpha alpha = Alpha::Zero();
  double theta_plus = 0;   ///< θ just after impact [rad]
  double theta_minus = 0;  ///< θ at heel strike [rad]
  double zeta_minus = 0;   ///< θ̇²/2 at heel strike [rad²/s²]
  double zeta_plus = 0;    ///< θ̇²/2 just after impact [rad²/s²]
  /// Zero-dynamics Poincaré multiplier dζ⁻_{k+1}/dζ⁻_k (< 1: the orbit is stable on the
  /// constraint surface).
  double zero_dynamics_multiplier = 0;
  double cost = 0;       ///< ∫‖u‖² dt / step length [N²·m·s]
  double step_time = 0;  ///< [s]
  /// Nominal torques at the phase grid s_i = i/(n−1), for feedforward [N·m].
  std::vector<biped::Torques> feedforward;

  /// q_d, dq_d/dθ, d²q_d/dθ² at phase θ (s is not clamped: Bézier polynomials extend).
  GaitReference ReferenceAt(double theta) const;
  /// Nominal torque at normalised phase s (piecewise linear in the grid, clamped to [0, 1]).
  biped::Torques FeedforwardAt(double s) const;
  /// The gait's post-impact state: the fixed point of its step map.
  biped::BipedState FixedPoint() const;
};

}  // namespace triprtd::gait
