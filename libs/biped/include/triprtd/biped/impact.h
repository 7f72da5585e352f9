#pragma once
/// Rigid, plastic, instantaneous impact of the swing foot, and leg relabelling (DESIGN.md §2).
///
/// The extended model adds the stance-foot position p = (x, y) to q: q_e = (q, p) ∈ R⁷.
/// At heel strike the old stance foot is free and the new one receives an impulse F₂:
///   [D_e  −E₂ᵀ] [q̇_e⁺]   [D_e q̇_e⁻]
///   [E₂    0  ] [F₂  ] = [   0    ],   E₂ = ∂p_swing/∂q_e,
/// which makes the new stance foot stop and conserves angular momentum about it.

#include <Eigen/LU>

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

/// The velocity part of the impact map for any scalar T (AutoDiff for the gait optimiser):
/// extended post-impact velocity q̇_e⁺ (old labels) and the impulse F₂, from q and q̇⁻.
template <typename T>
struct ImpactVelocityT {
  Eigen::Matrix<T, 7, 1> qe_dot_plus;
  Eigen::Matrix<T, 2, 1> impulse;
};
template <typename T>
ImpactVelocityT<T> ImpactVelocityMap(const BipedModel& model, const Eigen::Matrix<T, 5, 1>& q,
                                     const Eigen::Matrix<T, 5, 1>& qd, bool prosthesis_in_stance);

/// Everything the impact produced, before and after relabelling.
struct ImpactResult {
  BipedState post;                ///< relabelled post-impact state (new stance leg)
  Vec7 qe_dot_plus;               ///< extended post-impact velocity, old labels
  Vec2 impulse;                   ///< F₂ on the new stance foot: (tangential, normal) [N·s]
  Vec2 old_stance_foot_velocity;  ///< after impact [m/s]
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

template <typename T>
ImpactVelocityT<T> ImpactVelocityMap(const BipedModel& model, const Eigen::Matrix<T, 5, 1>& q,
                                     const Eigen::Matrix<T, 5, 1>& qd, bool prosthesis_in_stance) {
  // D_e = [[M, m J_comᵀ], [m J_com, m I]], E₂ = [J_swing_foot, I].
  const double m = model.total_mass();
  const Eigen::Matrix<T, 5, 1> zero = Eigen::Matrix<T, 5, 1>::Zero();
  const Eigen::Matrix<T, 5, 5> mass = model.DynamicsT<T>(q, zero, prosthesis_in_stance).mass_matrix;
  const Eigen::Matrix<T, 2, 5> j_com = model.JacobianT<T>(Point::kCom, q, prosthesis_in_stance);
  const Eigen::Matrix<T, 2, 5> j_foot =
      model.JacobianT<T>(Point::kSwingFoot, q, prosthesis_in_stance);
  Eigen::Matrix<T, 9, 9> lhs = Eigen::Matrix<T, 9, 9>::Zero();
  lhs.template topLeftCorner<5, 5>() = mass;
  lhs.template block<5, 2>(0, 5) = m * j_com.transpose();
  lhs.template block<2, 5>(5, 0) = m * j_com;
  lhs.template block<2, 2>(5, 5) = T(m) * Eigen::Matrix<T, 2, 2>::Identity();
  lhs.template block<7, 2>(0, 7).template topRows<5>() = -j_foot.transpose();
  lhs.template block<7, 2>(0, 7).template bottomRows<2>() = -Eigen::Matrix<T, 2, 2>::Identity();
  lhs.template block<2, 5>(7, 0) = j_foot;
  lhs.template block<2, 2>(7, 5) = Eigen::Matrix<T, 2, 2>::Identity();
  // Right side D_e q̇_e⁻ with the stance foot at rest: (M q̇, m J_com q̇, 0).
  Eigen::Matrix<T, 9, 1> rhs = Eigen::Matrix<T, 9, 1>::Zero();
  rhs.template head<5>() = mass * qd;
  rhs.template segment<2>(5) = m * (j_com * qd);
  const Eigen::Matrix<T, 9, 1> sol = lhs.partialPivLu().solve(rhs);
  return {sol.template head<7>(), sol.template tail<2>()};
}

}  // namespace triprtd::biped
