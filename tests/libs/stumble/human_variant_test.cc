// Held-out humans (stumble/human_variant.h): parsing names the bad part, a variant changes
// only the human's recovery (gains scaled, noise within its range), the reaction delay moves
// the release by exactly the delay (the stumble is the same up to the undelayed release), and
// the final-configuration offsets move the final configuration by exactly themselves. A
// perturbed start (StumbleRunSettings::start) at the fixed point is the default run.
#include "triprtd/stumble/human_variant.h"

#include <gtest/gtest.h>

#include "support/biped_fixtures.h"
#include "support/stumble_fixtures.h"
#include "triprtd/common/check.h"

namespace triprtd::stumble {
namespace {

TEST(HumanVariant, ParsesKeysAndNamesTheBadPart) {
  Result<HumanVariant> v = ParseHumanVariant("gains=0.8");
  ASSERT_TRUE(v) << v.error().message;
  EXPECT_DOUBLE_EQ(v->swing_gain_scale, 0.8);
  EXPECT_EQ(v->name, "gains=0.8");
  v = ParseHumanVariant("delay=0.04,noise=0.02,gains=1.2");
  ASSERT_TRUE(v) << v.error().message;
  EXPECT_DOUBLE_EQ(v->reaction_delay, 0.04);
  EXPECT_DOUBLE_EQ(v->final_noise, 0.02);
  EXPECT_DOUBLE_EQ(v->swing_gain_scale, 1.2);
  for (const auto& [text, names] :
       {std::pair{"", "empty"}, std::pair{"gains", "not key=value"},
        std::pair{"gains=x", "gains: 'x' is not a number"}, std::pair{"speed=1", "'speed'"},
        std::pair{"gains=-1", "gains must be > 0"}, std::pair{"delay=2", "delay must be"},
        std::pair{"noise=-0.1", "noise must be"}, std::pair{"gains=0.8,", "''"}}) {
    const Result<HumanVariant> bad = ParseHumanVariant(text);
    ASSERT_FALSE(bad) << text;
    EXPECT_NE(bad.error().message.find(names), std::string::npos)
        << text << ": " << bad.error().message;
  }
}

TEST(HumanVariant, ChangesOnlyTheHumansRecovery) {
  const ToeCatchConfig library = testing::ObstacleCatchAt0439();
  EXPECT_EQ(library.reaction_delay, 0.0);
  EXPECT_EQ(library.final_hip_offset, 0.0);
  EXPECT_EQ(library.final_knee_offset, 0.0);
  Rng rng = MakeRng(3);
  for (int i = 0; i < 200; ++i) {
    const ToeCatchConfig c = WithHuman(library, {"x", 0.8, 0.03, 0.02}, &rng);
    EXPECT_DOUBLE_EQ(c.swing_kp, 0.8 * library.swing_kp);
    EXPECT_DOUBLE_EQ(c.swing_kd, 0.8 * library.swing_kd);
    EXPECT_DOUBLE_EQ(c.reaction_delay, 0.03);
    EXPECT_LE(std::abs(c.final_hip_offset), 0.02);
    EXPECT_LE(std::abs(c.final_knee_offset), 0.02);
    EXPECT_EQ(c.knee_kp, library.knee_kp);
    EXPECT_EQ(c.torso_kp, library.torso_kp);
    EXPECT_EQ(c.hold_torque_limit, library.hold_torque_limit);
    EXPECT_EQ(c.obstacle_height_above_toe, library.obstacle_height_above_toe);
  }
  for (const HumanVariant& v : DefaultHeldOutHumans()) EXPECT_TRUE(ParseHumanVariant(v.name));
}

class HumanVariantStumble : public ::testing::Test {
 protected:
  void SetUp() override {
    Result<gait::Gait> gait = testing::Gait0439();
    ASSERT_TRUE(gait) << gait.error().message;
    gait_ = *gait;
  }
  const biped::BipedModel model_{biped::RabbitParams()};
  gait::Gait gait_;
  ToeCatchConfig config_ = testing::ObstacleCatchAt0439();
  StumbleRunSettings run_;
};

TEST_F(HumanVariantStumble, TheReactionDelayMovesTheReleaseByExactlyTheDelay) {
  const StumbleOutcome on_time =
      SimulateStumble(model_, gait_, config_, StumbleSpec::Nominal(0.5), run_);
  ToeCatchConfig late = config_;
  late.reaction_delay = 0.03;
  const StumbleOutcome delayed =
      SimulateStumble(model_, gait_, late, StumbleSpec::Nominal(0.5), run_);
  EXPECT_DOUBLE_EQ(delayed.times.onset, on_time.times.onset);
  EXPECT_GT(on_time.times.release, on_time.times.onset);
  EXPECT_NEAR(delayed.times.release, on_time.times.release + 0.03, 1e-9);
  EXPECT_GT((delayed.release_state.q - on_time.release_state.q).norm(), 1e-4);
}

TEST_F(HumanVariantStumble, TheFinalOffsetsMoveTheFinalConfigurationByThemselves) {
  const ToeCatchController library(model_, gait_, config_, StumbleSpec::Nominal(0.3));
  ToeCatchConfig off = config_;
  off.final_hip_offset = 0.02;
  off.final_knee_offset = -0.01;
  const ToeCatchController moved(model_, gait_, off, StumbleSpec::Nominal(0.3));
  EXPECT_NEAR(moved.final_configuration().swing_hip - library.final_configuration().swing_hip, 0.02,
              1e-15);
  EXPECT_NEAR(moved.final_configuration().swing_knee - library.final_configuration().swing_knee,
              -0.01, 1e-15);
}

TEST_F(HumanVariantStumble, AStartAtTheFixedPointIsTheDefaultRun) {
  const StumbleOutcome by_default =
      SimulateStumble(model_, gait_, config_, StumbleSpec::Nominal(0.5), run_);
  StumbleRunSettings from = run_;
  from.start = gait_.FixedPoint();
  const StumbleOutcome started =
      SimulateStumble(model_, gait_, config_, StumbleSpec::Nominal(0.5), from);
  EXPECT_EQ(started.times.onset, by_default.times.onset);
  EXPECT_EQ(started.onset_state.q, by_default.onset_state.q);
  EXPECT_EQ(started.recovered, by_default.recovered);
  from.start->q[0] = NAN;
  EXPECT_THROW(SimulateStumble(model_, gait_, config_, StumbleSpec::Nominal(0.5), from),
               ContractViolation);
}

}  // namespace
}  // namespace triprtd::stumble
