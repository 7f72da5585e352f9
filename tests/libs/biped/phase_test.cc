#include "triprtd/biped/phase.h"

#include <cmath>

#include <gtest/gtest.h>

#include "support/biped_fixtures.h"
#include "triprtd/common/check.h"

namespace triprtd::biped {
namespace {

// θ is the angle of the hip → stance-foot line from the downward vertical, negated; with
// equal femur and tibia the knee bisects it, so the formula is exact.
TEST(PhaseTest, PhaseEqualsGeometricStanceLegAngle) {
  const BipedModel model(RabbitParams());
  Rng rng = MakeRng(11);
  for (int i = 0; i < 1000; ++i) {
    const Vec5 q = testing::RandomConfiguration(&rng);
    const Vec2 foot_from_hip = -model.Position(Point::kHip, q, true);
    const double geometric = -std::atan2(foot_from_hip.x(), -foot_from_hip.y());
    ASSERT_NEAR(Phase(q), geometric, 1e-12);
  }
}

TEST(PhaseTest, RateIsGradientTimesVelocity) {
  Rng rng = MakeRng(12);
  const Vec5 q = testing::RandomConfiguration(&rng);
  const Vec5 qd = testing::RandomVelocity(&rng);
  const double fd = (Phase(q + 1e-6 * qd) - Phase(q - 1e-6 * qd)) / 2e-6;
  EXPECT_NEAR(PhaseRate(qd), fd, 1e-8);
}

TEST(PhaseTest, NormalizedPhase) {
  EXPECT_DOUBLE_EQ(NormalizedPhase(-0.2, -0.2, 0.3), 0.0);
  EXPECT_DOUBLE_EQ(NormalizedPhase(0.3, -0.2, 0.3), 1.0);
  EXPECT_DOUBLE_EQ(NormalizedPhase(0.05, -0.2, 0.3), 0.5);
  EXPECT_THROW(NormalizedPhase(0.0, 0.1, 0.1), ContractViolation);
}

TEST(PhaseTest, GuardIsSwingFootHeight) {
  const BipedModel model(RabbitParams());
  EXPECT_NEAR(SwingFootHeight(model, testing::TextbookImpactConfiguration(), true), 0.0, 1e-3);
  // Standing straight with both legs together: swing foot on the ground.
  EXPECT_NEAR(SwingFootHeight(model, Vec5::Zero(), true), 0.0, 1e-15);
  Vec5 q = Vec5::Zero();
  q[kSwingKnee] = -0.5;  // flex the swing knee: the foot lifts
  EXPECT_GT(SwingFootHeight(model, q, true), 0.0);
}

}  // namespace
}  // namespace triprtd::biped
