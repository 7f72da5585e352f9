#pragma once
/// Rigid, plastic, instantaneous impact of the swing foot, and leg relabelling (DESIGN.md §2).
///
/// The extended model adds the stance-foot position p = (x, y) to q: q_e = (q, p) ∈ R⁷.
/// At heel strike the old stance foot is free and the new one receives an impulse F₂:
///   [D_e  −E₂ᵀ] [q̇_e⁺]   [D_e q̇_e⁻]
///   [E₂    0  ] [F₂  ] = [   0    ],   E₂ = ∂p_swing/∂q_e,
/// which makes the new stance foot stop and conserves angular momentum about it.

#include "triprtd/biped/model.h"

namespace triprtd::biped {

using Mat7 = Eigen::Matrix<double, 7, 7>;
using Vec7 = Eigen::Matrix<double, 7, 1>;

/// D_e(q): mass matrix of the extended (floating) model, coordinates (q, p_stance_foot).
Mat7 ExtendedMassMatrix(const BipedModel& model, const Vec5& q, bool prosthesis_in_stance);
/// E₂(q) = [J_swing_foot(q), I₂]: the swing-foot Jacobian in extended coordinates.
Eigen::Matrix<double, 2, 7> ExtendedSwingFootJacobian(const BipedModel& model, const Vec5& q,
                                                      bool prosthesis_in_stance);

/// Swaps the legs' labels: stance ↔ swing hip, stance ↔ swing knee; flips the prosthesis flag.
/// An involution.
BipedState Relabel(const BipedState& state);
/// The permutation matrix used by Relabel (its own inverse).
const Mat5& RelabelMatrix();

/// Everything the impact produced, before and after relabelling.
struct ImpactResult {
  BipedState post;               ///< relabelled post-impact state (new stance leg)
  Vec7 qe_dot_plus;              ///< extended post-impact velocity, old labels
  Vec2 impulse;                  ///< F₂ on the new stance foot: (tangential, normal) [N·s]
  Vec2 old_stance_foot_velocity; ///< after impact [m/s]
  bool normal_impulse_positive = false;
  bool within_friction_cone = false;  ///< |F₂,t| ≤ μ F₂,n
  bool old_stance_lifts_off = false;  ///< old stance foot moves upward after impact
  bool admissible() const {
    return normal_impulse_positive && within_friction_cone && old_stance_lifts_off;
  }
};

/// Applies the impact map to the pre-impact state `pre` (stance foot at rest, swing foot on
/// the ground) and relabels. Throws ContractViolation for a non-finite state.
ImpactResult ApplyImpact(const BipedModel& model, const BipedState& pre);

/// Angular momentum of the extended model about `point` (world frame, relative to the
/// stance-foot origin), with generalized velocity q̇_e = (q̇, ṗ) [kg·m²/s].
double AngularMomentumAbout(const BipedModel& model, const Vec5& q, const Vec7& qe_dot,
                            bool prosthesis_in_stance, const Vec2& point);

}  // namespace triprtd::biped
