#pragma once
/// A trip obstacle: a vertical face in front of the swing toe (DESIGN.md §3, decided
/// 2026-12-21). The face is part of the model, not of anybody's controller.
///
/// Contact is one-sided and horizontal: the face can only push the toe back (λx ≤ 0), never
/// pull it, and it is frictionless, so the toe may slide up or down it. With the stance foot
/// pinned (minimal coordinates) and j = ∂x_toe/∂q the toe's horizontal Jacobian row:
///   impact   M (q̇⁺ − q̇⁻) = jᵀ Λ,  j q̇⁺ = 0          (plastic: the toe stops in x),
///   contact  M q̈ + C q̇ + G = B u + jᵀ λ,  j q̈ + j̇ q̇ = 0,
/// solved through the scalar Schur complement j M⁻¹ jᵀ. The stance foot takes the rest of
/// the momentum change: F_stance = m (a_com − g) − (λ, 0), and the same for impulses.

#include "triprtd/biped/model.h"

namespace triprtd::biped {

/// The obstacle's face in the stance-foot frame of the step it stands in.
struct ObstacleFace {
  double x = 0;    ///< horizontal position of the face [m]
  double top = 0;  ///< height of its top edge [m]
};

/// Single-support accelerations with the swing toe held against the face.
struct ToeContactDynamics {
  Vec5 qdd = Vec5::Zero();  ///< [rad/s²]
  /// λx: the face's horizontal force on the toe [N]; ≤ 0 while the face pushes back. A
  /// positive value is the pull the face cannot give: the toe leaves it.
  double force_x = 0;
};
ToeContactDynamics ConstrainedToeDynamics(const BipedModel& model, const Vec5& q, const Vec5& qd,
                                          const Torques& u, bool prosthesis_in_stance);

/// The ground reaction on the stance foot while the face pushes the toe with force_x:
/// (tangential, normal) [N].
Vec2 StanceReactionWithToeForce(const BipedModel& model, const Vec5& q, const Vec5& qd,
                                const Vec5& qdd, double force_x, bool prosthesis_in_stance);

/// The plastic impact of the toe on the face.
struct ToeImpactResult {
  BipedState post;       ///< the toe's x-velocity is 0 after it
  double impulse_x = 0;  ///< Λ on the toe [N·s], ≤ 0 (0 when the toe was not moving in)
  Vec2 stance_impulse = Vec2::Zero();        ///< on the stance foot (tangential, normal) [N·s]
  bool stance_not_pulled = false;            ///< stance normal impulse ≥ 0
  bool stance_within_friction_cone = false;  ///< |P_t| ≤ μ P_n
  bool admissible() const { return stance_not_pulled && stance_within_friction_cone; }
};
/// Throws ContractViolation for a non-finite state.
ToeImpactResult ApplyToeImpact(const BipedModel& model, const BipedState& pre);

}  // namespace triprtd::biped
