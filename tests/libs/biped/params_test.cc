#include "triprtd/biped/params.h"

#include <gtest/gtest.h>

namespace triprtd::biped {
namespace {

TEST(ParamsTest, DefaultsAreRabbit) {
  const BipedParams p = RabbitParams();
  EXPECT_TRUE(p.Validate().has_value());
  EXPECT_DOUBLE_EQ(p.torso.inertia, 1.33);
  EXPECT_DOUBLE_EQ(p.tibia.com, 0.24);
  EXPECT_DOUBLE_EQ(p.friction_coefficient, 0.6);
}

TEST(ParamsTest, LengthsMatchWithinTheRelativeTolerance) {
  EXPECT_TRUE(LengthsMatch(0.4, 0.4 * (1 + 0.5 * kLengthMatchTolerance)));
  EXPECT_FALSE(LengthsMatch(0.4, 0.4 * (1 + 2 * kLengthMatchTolerance)));
  ASSERT_TRUE(RabbitParams().Validate());
  BipedParams unequal = RabbitParams();
  unequal.tibia.length *= 1.01;
  const Result<void> v = unequal.Validate();
  ASSERT_FALSE(v);
  EXPECT_NE(v.error().message.find("femur.length"), std::string::npos) << v.error().message;
}

}  // namespace
}  // namespace triprtd::biped
