#include "triprtd/stumble/swing_leg_ik.h"

#include <cmath>

#include <Eigen/LU>

#include "triprtd/common/check.h"

namespace triprtd::stumble {

using biped::kSwingHip;
using biped::kSwingKnee;
using biped::Point;

SwingLegReference SwingLegInverseKinematics(const biped::BipedModel& model,
                                            const biped::BipedState& x,
                                            const Eigen::Vector2d& foot_target,
                                            const Eigen::Vector2d& foot_target_velocity,
                                            double min_knee_flexion) {
  TRIPRTD_THROW_UNLESS(foot_target.allFinite() && foot_target_velocity.allFinite(),
                       "SwingLegInverseKinematics: non-finite foot target");
  TRIPRTD_THROW_UNLESS(min_knee_flexion >= 0.0 && min_knee_flexion < 1.0,
                       "SwingLegInverseKinematics: min_knee_flexion must be in [0, 1) rad");
  const bool pis = x.prosthesis_in_stance;
  SwingLegReference out;
  // A target farther than the shortest allowed leg reaches is pulled onto that circle (the
  // foot then points at the target): Newton would otherwise chase the singularity.
  const biped::Vec2 hip = model.Position(Point::kHip, x.q, pis);
  const double femur = model.params().femur.length, tibia = model.params().tibia.length;
  const double max_reach =
      std::sqrt(femur * femur + tibia * tibia + 2.0 * femur * tibia * std::cos(min_knee_flexion));
  Eigen::Vector2d target = foot_target;
  const Eigen::Vector2d from_hip = target - hip;
  if (from_hip.norm() > max_reach) {
    target = hip + from_hip * (max_reach / from_hip.norm());
    out.reachable = false;
  }

  biped::Vec5 q = x.q;
  q[kSwingKnee] = std::min(q[kSwingKnee], -min_knee_flexion);
  for (int iteration = 0; iteration < 20; ++iteration) {
    const biped::Vec2 error = target - model.Position(Point::kSwingFoot, q, pis);
    if (error.norm() < 1e-12) break;
    const biped::Mat2x5 jacobian = model.Jacobian(Point::kSwingFoot, q, pis);
    Eigen::Matrix2d j2;
    j2 << jacobian.col(kSwingHip), jacobian.col(kSwingKnee);
    const Eigen::Vector2d step = j2.partialPivLu().solve(error);
    q[kSwingHip] += step[0];
    q[kSwingKnee] = std::min(q[kSwingKnee] + step[1], -min_knee_flexion);
  }
  out.q << q[kSwingHip], q[kSwingKnee];
  if (!out.reachable) return out;  // a pointing reference: rates of the clamp are not defined

  const biped::Mat2x5 jacobian = model.Jacobian(Point::kSwingFoot, q, pis);
  Eigen::Matrix2d j2;
  j2 << jacobian.col(kSwingHip), jacobian.col(kSwingKnee);
  biped::Vec5 qd_rest = x.qd;
  qd_rest[kSwingHip] = qd_rest[kSwingKnee] = 0.0;
  out.qd = j2.partialPivLu().solve(foot_target_velocity - jacobian * qd_rest);
  return out;
}

}  // namespace triprtd::stumble
