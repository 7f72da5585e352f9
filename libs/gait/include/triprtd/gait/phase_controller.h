#pragma once
/// The nominal phase-based controller: every actuated joint tracks the gait's q_d(θ) with
/// q̇_d = (dq_d/dθ)·θ̇ by PD, on top of the gait's nominal torque at the current phase:
///   u = u_ff(s) − Kp (q_a − q_a,d(θ)) − Kd (q̇_a − q̇_a,d), saturated at ±torque_limit.
/// Gains are positive (the paper's eq. (8) writes G1 = −Kp, G2 = −Kd).

#include "triprtd/biped/hybrid_simulator.h"
#include "triprtd/gait/gait.h"

namespace triprtd::gait {

struct PhaseControllerConfig {
  biped::Vec4 kp = biped::Vec4::Constant(1500.0);  ///< [N·m/rad]
  biped::Vec4 kd = biped::Vec4::Constant(60.0);    ///< [N·m·s/rad]
  double torque_limit = 100.0;                     ///< [N·m]
  bool feedforward = true;                         ///< add the gait's nominal torque
  /// Throws ContractViolation naming the bad field.
  void Validate() const;
};

class PhaseController final : public biped::Controller {
 public:
  /// `gait` must outlive the controller.
  PhaseController(const Gait& gait, PhaseControllerConfig config);
  biped::Torques Compute(double t, const biped::BipedState& x,
                         const biped::ControlContext& context) override;

 private:
  const Gait& gait_;
  PhaseControllerConfig config_;
};

}  // namespace triprtd::gait
