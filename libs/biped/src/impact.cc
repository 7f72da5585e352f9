#include "triprtd/biped/impact.h"

#include <Eigen/LU>

#include "triprtd/common/check.h"

namespace triprtd::biped {

Mat7 ExtendedMassMatrix(const BipedModel& model, const Vec5& q, bool prosthesis_in_stance) {
  // Every point moves with the stance-foot velocity added: v_i = J_i q̇ + ṗ, so
  // D_e = [[M, m J_comᵀ], [m J_com, m I]].
  const double m = model.total_mass();
  const Mat2x5 j_com = model.Jacobian(Point::kCom, q, prosthesis_in_stance);
  Mat7 de;
  de.topLeftCorner<5, 5>() = model.MassMatrix(q, prosthesis_in_stance);
  de.topRightCorner<5, 2>() = m * j_com.transpose();
  de.bottomLeftCorner<2, 5>() = m * j_com;
  de.bottomRightCorner<2, 2>() = m * Eigen::Matrix2d::Identity();
  return de;
}

Eigen::Matrix<double, 2, 7> ExtendedSwingFootJacobian(const BipedModel& model, const Vec5& q,
                                                      bool prosthesis_in_stance) {
  Eigen::Matrix<double, 2, 7> e2;
  e2.leftCols<5>() = model.Jacobian(Point::kSwingFoot, q, prosthesis_in_stance);
  e2.rightCols<2>().setIdentity();
  return e2;
}

const Mat5& RelabelMatrix() {
  static const Mat5 r = [] {
    Mat5 m = Mat5::Zero();
    m(kTorso, kTorso) = 1.0;
    m(kStanceHip, kSwingHip) = 1.0;
    m(kSwingHip, kStanceHip) = 1.0;
    m(kSwingKnee, kStanceKnee) = 1.0;
    m(kStanceKnee, kSwingKnee) = 1.0;
    return m;
  }();
  return r;
}

BipedState Relabel(const BipedState& state) {
  BipedState out;
  out.q = RelabelMatrix() * state.q;
  out.qd = RelabelMatrix() * state.qd;
  out.prosthesis_in_stance = !state.prosthesis_in_stance;
  return out;
}

ImpactResult ApplyImpact(const BipedModel& model, const BipedState& pre) {
  ThrowUnlessFinite(pre.q, "ApplyImpact: q", kCoordinateNames.data());
  ThrowUnlessFinite(pre.qd, "ApplyImpact: qd", kCoordinateNames.data());
  const bool pis = pre.prosthesis_in_stance;
  const ImpactVelocityT<double> map = ImpactVelocityMap<double>(model, pre.q, pre.qd, pis);
  ImpactResult result;
  result.qe_dot_plus = map.qe_dot_plus;
  result.impulse = map.impulse;
  result.old_stance_foot_velocity = result.qe_dot_plus.tail<2>();
  const double mu = model.params().friction_coefficient;
  result.normal_impulse_positive = result.impulse.y() > 0.0;
  result.within_friction_cone = std::abs(result.impulse.x()) <= mu * result.impulse.y();
  result.old_stance_lifts_off = result.old_stance_foot_velocity.y() > 0.0;

  BipedState post_unlabelled{pre.q, result.qe_dot_plus.head<5>(), pis};
  result.post = Relabel(post_unlabelled);
  return result;
}

double AngularMomentumAbout(const BipedModel& model, const Vec5& q, const Vec7& qe_dot,
                            bool prosthesis_in_stance, const Vec2& point) {
  const Vec5 qd = qe_dot.head<5>();
  const Vec2 foot_velocity = qe_dot.tail<2>();
  const Vec5 omega = BipedModel::LinkAngleMap() * qd;
  double h = 0.0;
  for (int l = 0; l < kNumLinks; ++l) {
    const Link link = static_cast<Link>(l);
    const Point com = LinkCom(link);
    const Vec2 r = model.Position(com, q, prosthesis_in_stance) - point;
    const Vec2 v = model.Velocity(com, q, qd, prosthesis_in_stance) + foot_velocity;
    const double m = model.link_mass(link, prosthesis_in_stance);
    h += m * (r.x() * v.y() - r.y() * v.x()) +
         model.link_inertia(link, prosthesis_in_stance) * omega[l];
  }
  return h;
}

}  // namespace triprtd::biped
