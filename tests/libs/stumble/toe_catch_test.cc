// Tests of the toe-catch pieces that need no gait optimisation: the swing-leg inverse
// kinematics (oracle: forward kinematics and finite differences along the motion) and the
// contract checks on k and on the configuration.
#include <gtest/gtest.h>

#include "support/biped_fixtures.h"
#include "triprtd/common/check.h"
#include "triprtd/common/rng.h"
#include "triprtd/stumble/swing_leg_ik.h"
#include "triprtd/stumble/toe_catch.h"
#include "triprtd/stumble/trajectory_fit.h"

namespace triprtd::stumble {
namespace {

using biped::BipedState;
using biped::Point;

TEST(SwingLegInverseKinematics, PutsTheFootOnReachableTargets) {
  const biped::BipedModel model = testing::LightProsthesisModel();
  Rng rng = MakeRng(41, 0);
  double worst = 0;
  for (int trial = 0; trial < 500; ++trial) {
    BipedState x = testing::TextbookPostImpactState(model);
    x.q += UniformVector<5>(&rng, biped::Vec5::Constant(-0.2), biped::Vec5::Constant(0.2));
    x.q[biped::kSwingKnee] = -0.3 - 0.5 * UniformScalar(&rng, 0.0, 1.0);
    // A target the leg reaches with the knee flexed: the foot of a nearby flexed posture.
    biped::Vec5 q_target = x.q;
    q_target[biped::kSwingHip] += UniformScalar(&rng, -0.1, 0.1);
    q_target[biped::kSwingKnee] = -0.2 - 0.7 * UniformScalar(&rng, 0.0, 1.0);
    const biped::Vec2 foot = model.Position(Point::kSwingFoot, q_target, true);
    const SwingLegReference ref =
        SwingLegInverseKinematics(model, x, foot, Eigen::Vector2d::Zero());
    ASSERT_TRUE(ref.reachable);
    biped::Vec5 q = x.q;
    q[biped::kSwingHip] = ref.q[0];
    q[biped::kSwingKnee] = ref.q[1];
    worst = std::max(worst, (model.Position(Point::kSwingFoot, q, true) - foot).norm());
  }
  testing::ReportMeasured("IK foot position error [m]", worst);
  EXPECT_LT(worst, 1e-10);
}

TEST(SwingLegInverseKinematics, RatesMatchFiniteDifferencesAlongTheMotion) {
  const biped::BipedModel model = testing::LightProsthesisModel();
  BipedState x = testing::TextbookPostImpactState(model);
  x.q[biped::kSwingKnee] = -0.6;
  const biped::Vec2 p0 = model.Position(Point::kSwingFoot, x.q, true);
  const biped::Vec2 v(0.3, -0.2);  // target velocity
  const SwingLegReference ref = SwingLegInverseKinematics(model, x, p0, v);
  // Move the body along q̇ and the target along v for ±h; central differences of the IK.
  const double h = 1e-6;
  auto solve_at = [&](double dt) {
    BipedState y = x;
    y.q += x.qd * dt;
    y.q[biped::kSwingHip] = ref.q[0];
    y.q[biped::kSwingKnee] = ref.q[1];
    return SwingLegInverseKinematics(model, y, p0 + v * dt, v).q;
  };
  const Eigen::Vector2d fd = (solve_at(h) - solve_at(-h)) / (2 * h);
  testing::ReportMeasured("IK rate vs central difference [rad/s]", (fd - ref.qd).norm());
  EXPECT_LT((fd - ref.qd).norm(), 1e-5);
}

TEST(SwingLegInverseKinematics, FlagsTargetsBeyondReach) {
  const biped::BipedModel model = testing::LightProsthesisModel();
  const BipedState x = testing::TextbookPostImpactState(model);
  const biped::Vec2 hip = model.Position(Point::kHip, x.q, true);
  const SwingLegReference ref =
      SwingLegInverseKinematics(model, x, hip + biped::Vec2(0.0, -5.0), Eigen::Vector2d::Zero());
  EXPECT_FALSE(ref.reachable);
  EXPECT_LE(ref.q[1], -0.05 + 1e-12);  // the knee stays off the straight-leg singularity
  EXPECT_THROW(SwingLegInverseKinematics(model, x, biped::Vec2(NAN, 0.0), Eigen::Vector2d::Zero()),
               ContractViolation);
}

TEST(ToeCatchConfig, RejectsBadFieldsByName) {
  ToeCatchConfig c;
  c.onset_phase = 0.9;  // after the release
  try {
    c.Validate();
    FAIL() << "no throw";
  } catch (const ContractViolation& e) {
    EXPECT_NE(std::string(e.what()).find("onset_phase"), std::string::npos) << e.what();
  }
  c = ToeCatchConfig{};
  c.hold_torque_limit = 0.0;
  EXPECT_THROW(c.Validate(), ContractViolation);
  c = ToeCatchConfig{};
  c.retraction_rate = -1.0;
  EXPECT_THROW(c.Validate(), ContractViolation);
}

// The fit extrapolates in k over [-0.5, 1.5] (the target sets sample a little beyond [0, 1]).
TEST(JointVelocityFit, KBeyondTheExtrapolationRangeIsAnError) {
  JointVelocityFit fit;
  EXPECT_THROW(fit.Velocity(0.5, 1.51), ContractViolation);
  EXPECT_THROW(fit.Position(0.5, -0.51), ContractViolation);
  EXPECT_NO_THROW(fit.Position(0.5, -0.2));
  EXPECT_THROW(fit.Position(1.2, 0.5), ContractViolation);
}

}  // namespace
}  // namespace triprtd::stumble
