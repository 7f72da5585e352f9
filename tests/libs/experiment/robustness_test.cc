// The robustness study's parts (experiment/onset.h, robustness.h): the in-process planner
// refuses an onset outside the region the reachable sets hold for (and plans inside it), a
// perturbed start is the fixed point when nothing is perturbed and stays off the ground when
// it is, and the counts of a set of trials add up.
#include "triprtd/experiment/robustness.h"

#include <gtest/gtest.h>

#include "support/fit_fixtures.h"
#include "support/stumble_fixtures.h"
#include "triprtd/common/check.h"
#include "triprtd/targetset/target_set_io.h"

namespace triprtd::experiment {
namespace {

class RobustnessTest : public testing::RabbitFitsTest {};

TEST_F(RobustnessTest, ThePlannerRefusesAnOnsetOutsideTheRegionAndPlansInside) {
  Result<std::vector<targetset::TargetSet>> targets = targetset::LoadTargetSets(
      testing::SourceDir() / "tests" / "fixtures" / "targetsets_rabbit.json");
  ASSERT_TRUE(targets) << targets.error().message;
  const reach::HeelStrikeReach reach(model_, *fits_);
  ExperimentSettings settings;
  settings.ipopt = false;
  StepLengthInputs in;
  in.fit = &(*fits_)[4];
  in.target = &(*targets)[4];
  const planner::StepSafety safety(model_, *fits_, in.knee.envelope, {});
  const auto plan = [&](const biped::Vec5& q0) {
    KhResult r;
    r.step = 4;
    r.k_h = reach::UniformSubinterval(5, 10);
    PlanInProcess(reach, &safety, in, q0, settings, &r);
    return r;
  };
  const KhResult inside = plan(in.fit->onset_state.q);
  EXPECT_FALSE(inside.refused);
  ASSERT_EQ(inside.exact_status.size(), 10u);
  for (planner::PlanStatus s : inside.exact_status) EXPECT_NE(s, planner::PlanStatus::kBadInput);
  biped::Vec5 off = in.fit->onset_state.q;
  off[biped::kTorso] -= 1.2 * reach::kOnsetAngleTolerance;
  const KhResult outside = plan(off);
  EXPECT_TRUE(outside.refused);
  EXPECT_FALSE(outside.feasible);
  EXPECT_NE(outside.refusal.find("onset region"), std::string::npos) << outside.refusal;
  EXPECT_NE(outside.refusal.find("q_h1_torso"), std::string::npos) << outside.refusal;
  ASSERT_EQ(outside.exact_status.size(), 10u);
  for (planner::PlanStatus s : outside.exact_status) EXPECT_EQ(s, planner::PlanStatus::kBadInput);
}

TEST_F(RobustnessTest, APerturbedStartIsTheFixedPointUnperturbedAndOffTheGroundPerturbed) {
  Result<gait::Gait> gait = testing::Gait0439();
  ASSERT_TRUE(gait) << gait.error().message;
  const stumble::StumbleRunSettings run;
  OnsetPerturbation none;
  none.angle = none.velocity = 0;
  none.steps_before = 0;
  Rng rng = MakeRng(1);
  Result<biped::BipedState> same =
      PerturbedStart(model_, *gait, gait::PhaseControllerConfig{}, none, run, &rng);
  ASSERT_TRUE(same) << same.error().message;
  EXPECT_EQ(same->q, gait->FixedPoint().q);
  EXPECT_EQ(same->qd, gait->FixedPoint().qd);
  OnsetPerturbation p;
  p.steps_before = 0;
  int differ = 0;
  for (int i = 0; i < 50; ++i) {
    Rng a = MakeRng(9, i), b = MakeRng(9, i);
    Result<biped::BipedState> x = PerturbedStart(model_, *gait, {}, p, run, &a);
    Result<biped::BipedState> y = PerturbedStart(model_, *gait, {}, p, run, &b);
    ASSERT_TRUE(x && y);
    EXPECT_EQ(x->q, y->q);  // the same draws, the same start
    EXPECT_GE(model_.Position(biped::Point::kSwingFoot, x->q, true).y(), 0.0);
    const biped::Vec5 dq = (x->q - gait->FixedPoint().q).cwiseAbs();
    EXPECT_LE(dq[biped::kTorso], p.angle + 1e-15);
    differ += dq.maxCoeff() > 0;
  }
  EXPECT_EQ(differ, 50);
  p.steps_before = 1;
  EXPECT_THROW(PerturbedStart(model_, *gait, {}, p, run, &rng), ContractViolation);
}

// A landing at these signed distances to X_T and X_R (the points do not matter here).
Landing At(double target_distance, double reach_distance) {
  Landing l;
  l.target_distance = target_distance;
  l.reach_distance = reach_distance;
  return l;
}

TEST(RobustCountsTest, CountsAddUp) {
  std::vector<RobustTrial> trials(6);
  trials[0].cause = TrialCause::kRecovered;
  trials[0].planned = true;
  trials[0].landing = At(-0.01, 0.002);
  trials[1].cause = TrialCause::kFellPlanned;
  trials[1].planned = true;
  trials[1].landing = At(0.003, 0.004);
  trials[2].cause = TrialCause::kFellPlanned;
  trials[2].planned = true;  // fell before its heel strike: no landing
  trials[3].refused = true;
  trials[3].nominal_recovered = true;
  trials[3].cause = TrialCause::kRecovered;
  trials[4].cause = TrialCause::kFellNominal;
  trials[5].cause = TrialCause::kFellPlanned;
  trials[5].planned = true;
  trials[5].landing = At(-0.002, -0.001);
  const RobustCounts c = CountTrials(trials);
  EXPECT_EQ(c.trials, 6);
  EXPECT_EQ(c.trip_rtd, 2);
  EXPECT_EQ(c.nominal, 1);
  EXPECT_EQ(c.planned, 4);
  EXPECT_EQ(c.refused, 1);
  EXPECT_EQ(c.unsound, 3);
  EXPECT_EQ(c.unsound_in_target, 1);
  EXPECT_EQ(c.unsound_outside_target, 1);
  EXPECT_EQ(c.landings, 3);
  EXPECT_EQ(c.in_target, 2);
  EXPECT_EQ(c.in_reach, 1);
  EXPECT_DOUBLE_EQ(c.max_outside_target, 0.003);
  EXPECT_DOUBLE_EQ(c.max_outside_reach, 0.004);
}

TEST(RobustnessSettingsTest, BadSettingsAreRefusedNamingTheField) {
  RobustnessSettings s;
  s.held_out_k_h = 1;
  EXPECT_THROW(s.Validate(), ContractViolation);
  s = {};
  s.adversarial_grid = 1;
  EXPECT_THROW(s.Validate(), ContractViolation);
  s = {};
  s.perturbation.velocity = 1.5;
  EXPECT_THROW(s.Validate(), ContractViolation);
  EXPECT_NO_THROW(RobustnessSettings{}.Validate());
}

}  // namespace
}  // namespace triprtd::experiment
