#include "triprtd/biped/toe_obstacle.h"

#include <cmath>

#include <Eigen/Cholesky>

#include "triprtd/common/check.h"

namespace triprtd::biped {
namespace {

// j = ∂x_toe/∂q and M⁻¹ jᵀ, the two pieces every toe-contact formula needs.
struct ToeDirection {
  Eigen::Matrix<double, 1, 5> j;
  Vec5 m_inv_jt;
  double schur = 0;  // j M⁻¹ jᵀ > 0 for a non-degenerate leg
};

ToeDirection ToeDirectionAt(const BipedModel& model, const Vec5& q, bool pis) {
  ToeDirection d;
  d.j = model.Jacobian(Point::kSwingFoot, q, pis).row(0);
  d.m_inv_jt = model.MassMatrix(q, pis).llt().solve(d.j.transpose());
  d.schur = d.j.dot(d.m_inv_jt);
  return d;
}

}  // namespace

ToeContactDynamics ConstrainedToeDynamics(const BipedModel& model, const Vec5& q, const Vec5& qd,
                                          const Torques& u, bool prosthesis_in_stance) {
  const ToeDirection d = ToeDirectionAt(model, q, prosthesis_in_stance);
  const Vec5 qdd_free = model.ForwardDynamics(q, qd, u, prosthesis_in_stance);
  const double jdot_qd =
      model.JacobianDotTimesVelocity(Point::kSwingFoot, q, qd, prosthesis_in_stance).x();
  ToeContactDynamics out;
  out.force_x = -(d.j.dot(qdd_free) + jdot_qd) / d.schur;
  out.qdd = qdd_free + d.m_inv_jt * out.force_x;
  return out;
}

Vec2 StanceReactionWithToeForce(const BipedModel& model, const Vec5& q, const Vec5& qd,
                                const Vec5& qdd, double force_x, bool prosthesis_in_stance) {
  return model.StanceGroundReaction(q, qd, qdd, prosthesis_in_stance) - Vec2(force_x, 0.0);
}

ToeImpactResult ApplyToeImpact(const BipedModel& model, const BipedState& pre) {
  ThrowUnlessFinite(pre.q, "ApplyToeImpact: q", kCoordinateNames.data());
  ThrowUnlessFinite(pre.qd, "ApplyToeImpact: qd", kCoordinateNames.data());
  const bool pis = pre.prosthesis_in_stance;
  const ToeDirection d = ToeDirectionAt(model, pre.q, pis);
  ToeImpactResult out;
  out.post = pre;
  const double toe_vx = d.j.dot(pre.qd);
  // Only a toe moving into the face is stopped; one moving away is left alone (no pull).
  out.impulse_x = toe_vx > 0.0 ? -toe_vx / d.schur : 0.0;
  out.post.qd = pre.qd + d.m_inv_jt * out.impulse_x;
  const Mat2x5 j_com = model.Jacobian(Point::kCom, pre.q, pis);
  out.stance_impulse =
      model.total_mass() * (j_com * (out.post.qd - pre.qd)) - Vec2(out.impulse_x, 0.0);
  const double mu = model.params().friction_coefficient;
  out.stance_not_pulled = out.stance_impulse.y() >= 0.0;
  out.stance_within_friction_cone = std::abs(out.stance_impulse.x()) <= mu * out.stance_impulse.y();
  return out;
}

}  // namespace triprtd::biped
