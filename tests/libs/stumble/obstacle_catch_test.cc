// The obstacle trip on a real gait (tests/fixtures/gait_0439.json) with the obstacle scenario
// of deploy/config/offline.yaml at that step length: the face stops the toe and only pushes,
// the stance foot stays inside its friction cone, the face does no work, the trunk pitches
// forward, the toe is lifted over the face, and bad obstacle settings are refused by name.
#include <gtest/gtest.h>

#include "support/biped_fixtures.h"
#include "support/stumble_fixtures.h"
#include "triprtd/common/check.h"
#include "triprtd/gait/gait_io.h"
#include "triprtd/stumble/toe_catch.h"

namespace triprtd::stumble {
namespace {

using biped::Point;

class ObstacleCatch : public ::testing::Test {
 protected:
  void SetUp() override {
    Result<gait::Gait> gait = testing::Gait0439();
    ASSERT_TRUE(gait) << gait.error().message;
    gait_ = *gait;
    config_ = testing::ObstacleCatchAt0439();
    run_.sample_interval = 1e-4;
  }
  // The library's plan at this step length and k = 5/9 (stumbles.md: (4, −2) at k = 0,
  // (−2.5, −1) at k = 1).
  StumbleOutcome Planned() const {
    const double k = 5.0 / 9.0;
    return SimulateStumble(model_, gait_, config_,
                           StumbleSpec::Planned(k, KneeVelocityPlan{4.0 - 6.5 * k, -2.0 + k}),
                           run_);
  }
  const biped::BipedModel model_{biped::RabbitParams()};
  gait::Gait gait_;
  ToeCatchConfig config_;
  StumbleRunSettings run_;
};

TEST_F(ObstacleCatch, TheFaceStopsTheToePushingOnlyWithTheStanceFootInItsCone) {
  const StumbleOutcome o = Planned();
  const biped::ObstacleRecord& face = o.result.obstacle;
  ASSERT_TRUE(face.placed);
  ASSERT_GE(face.impacts, 1);
  EXPECT_NEAR(face.first_impact_time, o.times.onset, 1e-12);
  EXPECT_LT(face.impulse_x, 0.0);
  // The face sits at the toe as it was at onset, its top obstacle_height_above_toe above.
  const biped::Vec2 toe0 = model_.Position(Point::kSwingFoot, o.onset_state.q, true);
  EXPECT_NEAR(face.face.x, toe0.x(), 1e-12);
  EXPECT_NEAR(face.face.top, toe0.y() + config_.obstacle_height_above_toe, 1e-12);
  testing::ReportMeasured("obstacle toe drift in x while against the face [m]", face.max_drift);
  testing::ReportMeasured("obstacle force on the toe, min [N]", face.min_force_x);
  testing::ReportMeasured("obstacle force on the toe, max [N]", face.max_force_x);
  testing::ReportMeasured("stance Fn during contact, min [N]", face.min_stance_normal);
  testing::ReportMeasured("stance |Ft|/Fn during contact, max", face.max_friction_ratio);
  EXPECT_LE(face.max_drift, 1e-6);  // the issue asks ≤ 1 mm; the constraint holds far tighter
  // ≤ 0 up to the rounding at the located release, where λx crosses 0.
  EXPECT_LE(face.max_force_x, 1e-9);
  EXPECT_GT(face.min_stance_normal, 0.0);
  EXPECT_LE(face.max_friction_ratio, model_.params().friction_coefficient);
  EXPECT_GT(face.contact_time, 0.0);
  // Right after the impact the toe does not move in x; in every sample the face pushes or is idle.
  bool checked_after_impact = false;
  for (const biped::Sample& s : o.result.samples) {
    EXPECT_LE(s.toe_force_x, 1e-9) << "t = " << s.t;
    if (!checked_after_impact && s.t > o.times.onset) {
      EXPECT_NEAR(model_.Velocity(Point::kSwingFoot, s.x.q, s.x.qd, true).x(), 0.0, 1e-8);
      checked_after_impact = true;
    }
    // The human's strength bounds the swing hip and knee while caught.
    if (s.step_index == 0 && s.t > o.times.onset && s.t < o.times.release) {
      EXPECT_LE(s.u.segment<2>(1).cwiseAbs().maxCoeff(), config_.hold_torque_limit + 1e-9);
    }
  }
  EXPECT_TRUE(checked_after_impact);
}

TEST_F(ObstacleCatch, TheFaceDoesNoWorkWhileItHoldsTheToe) {
  // Energy bookkeeping: with the toe fixed in x the face's force does no work, so the
  // mechanical energy changes by the joint torques' work alone, ∫ Σ u_j q̇_{j+1} dt.
  const StumbleOutcome o = Planned();
  const double t_end = std::min(o.times.release, o.result.obstacle.release_time);
  const biped::Sample* first = nullptr;
  const biped::Sample* last = nullptr;
  double work = 0.0;
  for (size_t i = 1; i < o.result.samples.size(); ++i) {
    const biped::Sample& a = o.result.samples[i - 1];
    const biped::Sample& b = o.result.samples[i];
    if (a.t <= o.times.onset || b.t >= t_end) continue;
    if (first == nullptr) first = &a;
    last = &b;
    const double pa = a.u.dot(a.x.qd.tail<4>()), pb = b.u.dot(b.x.qd.tail<4>());
    work += 0.5 * (pa + pb) * (b.t - a.t);
  }
  ASSERT_NE(first, nullptr);
  const double de = model_.TotalEnergy(last->x) - model_.TotalEnergy(first->x);
  testing::ReportMeasured("contact interval [s]", last->t - first->t);
  testing::ReportMeasured("energy change [J]", de);
  testing::ReportMeasured("joint work (trapezoid, 0.1 ms) [J]", work);
  EXPECT_GT(last->t - first->t, 0.01);
  EXPECT_NEAR(de, work, 1e-3 * std::max(1.0, std::abs(work)));
}

TEST_F(ObstacleCatch, ATripPitchesTheTrunkForwardAndTheToeIsLiftedOverTheFace) {
  const StumbleOutcome o = Planned();
  ASSERT_TRUE(o.completed_stumble_step) << o.failure;
  // Forward pitch is clockwise: q_h1 decreases.
  testing::ReportMeasured("trunk pitch at onset [rad]", o.onset_state.q[biped::kTorso]);
  testing::ReportMeasured("trunk pitch at release [rad]", o.release_state.q[biped::kTorso]);
  EXPECT_LT(o.release_state.q[biped::kTorso], o.onset_state.q[biped::kTorso]);
  const biped::ObstacleRecord& face = o.result.obstacle;
  EXPECT_TRUE(face.cleared);
  // The release rule: until the toe has cleared the top edge it never passes the face's plane
  // below the top (no second catch here either).
  EXPECT_EQ(face.impacts, 1);
  int before_clearing = 0;
  for (const biped::Sample& s : o.result.samples) {
    if (s.step_index != 0 || s.t >= face.cleared_time) break;
    const biped::Vec2 toe = model_.Position(Point::kSwingFoot, s.x.q, true);
    if (s.t > o.times.onset) ++before_clearing;
    if (toe.y() < face.face.top) {
      EXPECT_LE(toe.x(), face.face.x + 1e-9) << "toe through the face at t = " << s.t;
    }
  }
  EXPECT_GT(before_clearing, 100);
  EXPECT_GT(face.cleared_time, o.times.release);
}

TEST_F(ObstacleCatch, TheLibraryPlanRecoversAndTheNominalKneeFalls) {
  run_.sample_interval = 0.0;
  EXPECT_TRUE(Planned().recovered) << Planned().failure;
  const StumbleOutcome nominal =
      SimulateStumble(model_, gait_, config_, StumbleSpec::Nominal(5.0 / 9.0), run_);
  EXPECT_FALSE(nominal.recovered);
  EXPECT_NE(nominal.failure_phase, FailurePhase::kNone);
}

TEST(ObstacleConfig, BadSettingsAreRefusedNamingTheKey) {
  auto message_of = [](const ToeCatchConfig& c) -> std::string {
    try {
      c.Validate();
    } catch (const ContractViolation& e) {
      return e.what();
    }
    return "";
  };
  ToeCatchConfig negative;
  negative.obstacle_height_above_toe = -0.01;
  EXPECT_NE(message_of(negative).find("obstacle_height_above_toe"), std::string::npos);
  ToeCatchConfig early;
  early.onset_phase = 0.6;
  early.release_phase = 0.55;
  const std::string why = message_of(early);
  EXPECT_NE(why.find("onset_phase"), std::string::npos) << why;
  EXPECT_NE(why.find("release_phase"), std::string::npos) << why;
  // A face whose top is above the hip is no trip obstacle: refused when the controller is built.
  Result<gait::Gait> gait = testing::Gait0439();
  ASSERT_TRUE(gait) << gait.error().message;
  const biped::BipedModel model{biped::RabbitParams()};
  ToeCatchConfig tall = testing::ObstacleCatchAt0439();
  tall.obstacle_height_above_toe = 0.9;
  try {
    ToeCatchController controller(model, *gait, tall, StumbleSpec::Nominal(0.5));
    ADD_FAILURE() << "a face above the hip was accepted";
  } catch (const ContractViolation& e) {
    EXPECT_NE(std::string(e.what()).find("obstacle_height_above_toe"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("above the hip"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace triprtd::stumble
