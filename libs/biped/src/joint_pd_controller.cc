#include "triprtd/biped/joint_pd_controller.h"

#include "triprtd/biped/phase.h"
#include "triprtd/common/check.h"

namespace triprtd::biped {

void ValidatePdGains(const Vec4& kp, const Vec4& kd, double torque_limit, std::string_view owner) {
  const std::string name(owner);
  ThrowUnlessFinite(kp, name + ".kp");
  ThrowUnlessFinite(kd, name + ".kd");
  TRIPRTD_THROW_UNLESS((kp.array() >= 0).all() && (kd.array() >= 0).all(),
                       name << ": gains must be >= 0 (u = -Kp e - Kd edot), got kp = "
                            << kp.transpose() << ", kd = " << kd.transpose());
  TRIPRTD_THROW_UNLESS(torque_limit > 0, name << ".torque_limit must be > 0, got " << torque_limit);
}

void JointPdConfig::Validate() const {
  ValidatePdGains(kp, kd, torque_limit, "JointPdConfig");
  ThrowUnlessFinite(reference_offset, "JointPdConfig.reference_offset");
  ThrowUnlessFinite(reference_slope, "JointPdConfig.reference_slope");
}

JointPdController::JointPdController(JointPdConfig config) : config_(std::move(config)) {
  config_.Validate();
}

Torques JointPdController::Compute(double /*t*/, const BipedState& x,
                                   const ControlContext& /*context*/) {
  const double theta = Phase(x.q);
  const double theta_rate = PhaseRate(x.qd);
  const Vec4 error = x.q.tail<4>() - (config_.reference_offset + config_.reference_slope * theta);
  const Vec4 error_rate = x.qd.tail<4>() - config_.reference_slope * theta_rate;
  const Vec4 u = -config_.kp.cwiseProduct(error) - config_.kd.cwiseProduct(error_rate);
  return u.cwiseMax(-config_.torque_limit).cwiseMin(config_.torque_limit);
}

}  // namespace triprtd::biped
