#include "triprtd/biped/joint_pd_controller.h"

#include <gtest/gtest.h>

#include "triprtd/biped/phase.h"
#include "triprtd/common/check.h"

namespace triprtd::biped {
namespace {

TEST(JointPdControllerTest, ImplementsNegativeFeedbackOnPhaseReferences) {
  JointPdConfig config;
  config.kp << 100, 200, 300, 400;
  config.kd << 10, 20, 30, 40;
  config.reference_offset << 0.1, 0.2, -0.3, -0.1;
  config.reference_slope << -1.0, 1.0, 0.0, 0.5;
  config.torque_limit = 1e6;
  JointPdController controller(config);
  BipedState x;
  x.q << 0.05, -0.2, 0.1, -0.2, -0.05;
  x.qd << -1.0, 0.5, 0.3, -0.4, 0.2;
  const double theta = Phase(x.q), theta_rate = PhaseRate(x.qd);
  const Torques u = controller.Compute(0.0, x, {});
  for (int j = 0; j < 4; ++j) {
    const double e = x.q[j + 1] - (config.reference_offset[j] + config.reference_slope[j] * theta);
    const double ed = x.qd[j + 1] - config.reference_slope[j] * theta_rate;
    EXPECT_NEAR(u[j], -config.kp[j] * e - config.kd[j] * ed, 1e-12);
  }
}

TEST(JointPdControllerTest, SaturatesAtTheTorqueLimit) {
  JointPdConfig config;
  config.torque_limit = 50;
  JointPdController controller(config);
  BipedState x;
  x.q << 0, 2, -2, 1, -1;
  const Torques u = controller.Compute(0.0, x, {});
  EXPECT_DOUBLE_EQ(u.cwiseAbs().maxCoeff(), 50.0);
}

TEST(JointPdControllerTest, RejectsNegativeGainsAndBadLimits) {
  JointPdConfig config;
  config.kp[2] = -1;
  EXPECT_THROW(JointPdController{config}, ContractViolation);
  config = JointPdConfig{};
  config.torque_limit = 0;
  EXPECT_THROW(JointPdController{config}, ContractViolation);
}

}  // namespace
}  // namespace triprtd::biped
