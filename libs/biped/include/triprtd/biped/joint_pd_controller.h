#pragma once
/// A simple joint-space PD controller with references affine in the phase θ.
///
/// For each actuated joint j (stance hip, swing hip, swing knee, stance knee):
///   r_j(θ) = offset_j + slope_j θ,   e_j = q_j − r_j,   ė_j = q̇_j − slope_j θ̇,
///   u_j = −Kp_j e_j − Kd_j ė_j, saturated at ±torque_limit.
/// Gains are positive; the paper's eq. (8) writes the same law with G1 = −Kp, G2 = −Kd.

#include <string_view>

#include "triprtd/biped/hybrid_simulator.h"

namespace triprtd::biped {

/// Checks PD gains and a torque limit shared by every joint-space controller: finite,
/// gains ≥ 0 (u = −Kp e − Kd ė), limit > 0. `owner` names the config in the message.
void ValidatePdGains(const Vec4& kp, const Vec4& kd, double torque_limit, std::string_view owner);

struct JointPdConfig {
  Vec4 kp = Vec4::Constant(300.0);       ///< [N·m/rad]
  Vec4 kd = Vec4::Constant(30.0);        ///< [N·m·s/rad]
  Vec4 reference_offset = Vec4::Zero();  ///< [rad]
  Vec4 reference_slope = Vec4::Zero();   ///< [rad/rad]
  double torque_limit = 100.0;           ///< [N·m]
  /// Throws ContractViolation naming the bad field.
  void Validate() const;
};

class JointPdController final : public Controller {
 public:
  explicit JointPdController(JointPdConfig config);
  Torques Compute(double t, const BipedState& x, const ControlContext& context) override;
  const JointPdConfig& config() const { return config_; }

 private:
  JointPdConfig config_;
};

}  // namespace triprtd::biped
