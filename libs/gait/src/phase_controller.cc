#include "triprtd/gait/phase_controller.h"

#include "triprtd/biped/joint_pd_controller.h"
#include "triprtd/biped/phase.h"
#include "triprtd/common/check.h"

namespace triprtd::gait {

void PhaseControllerConfig::Validate() const {
  biped::ValidatePdGains(kp, kd, torque_limit, "PhaseControllerConfig");
}

PhaseController::PhaseController(const Gait& gait, PhaseControllerConfig config)
    : gait_(gait), config_(std::move(config)) {
  config_.Validate();
  TRIPRTD_THROW_UNLESS(gait_.theta_minus > gait_.theta_plus,
                       "PhaseController: gait has theta_minus <= theta_plus");
}

biped::Torques PhaseController::Compute(double /*t*/, const biped::BipedState& x,
                                        const biped::ControlContext& /*context*/) {
  const double theta = biped::Phase(x.q);
  const double theta_rate = biped::PhaseRate(x.qd);
  const GaitReference ref = gait_.ReferenceAt(theta);
  const biped::Vec4 error = x.q.tail<4>() - ref.q.tail<4>();
  const biped::Vec4 error_rate = x.qd.tail<4>() - ref.dq_dtheta.tail<4>() * theta_rate;
  biped::Vec4 u = -config_.kp.cwiseProduct(error) - config_.kd.cwiseProduct(error_rate);
  if (config_.feedforward) u += gait_.FeedforwardAt(ref.s);
  return u.cwiseMax(-config_.torque_limit).cwiseMin(config_.torque_limit);
}

}  // namespace triprtd::gait
