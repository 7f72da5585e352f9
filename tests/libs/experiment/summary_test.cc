// The experiment's summary (libs/experiment: Summarise) on a synthetic result: every trial's
// cause is counted once, the causes add up to the trials, only falls with the planned knee make
// a plan unsound, and the causes have the reports' names.
#include <gtest/gtest.h>

#include "synthetic_result.h"
#include "triprtd/experiment/experiment.h"

namespace triprtd::experiment {
namespace {

using testing::Synthetic;

TEST(ExperimentSummaryTest, CausesAreNamedForTheReportsKeys) {
  EXPECT_EQ(ToString(TrialCause::kRecovered), "recovered");
  EXPECT_EQ(ToString(TrialCause::kFellPlanned), "fell_planned");
  EXPECT_EQ(ToString(TrialCause::kFellNominal), "fell_nominal_or_fallback");
  EXPECT_EQ(ToString(TrialCause::kTransport), "transport");
}

TEST(ExperimentSummaryTest, CountsEveryTrialByCauseAndOnlyPlannedFallsAsUnsound) {
  const ExperimentSummary t = Summarise(Synthetic());
  EXPECT_EQ(t.Count(TrialCause::kRecovered), 2);
  EXPECT_EQ(t.Count(TrialCause::kFellPlanned), 1);
  EXPECT_EQ(t.Count(TrialCause::kFellNominal), 1);
  EXPECT_EQ(t.Count(TrialCause::kTransport), 1);
  int sum = 0;
  for (const TrialCause c : kTrialCauses) sum += t.Count(c);
  EXPECT_EQ(sum, t.trials + t.audits) << "the causes add up to the trials";
  EXPECT_EQ(t.trials, 2);
  EXPECT_EQ(t.audits, 3);
  EXPECT_EQ(t.rtd, 1);
  EXPECT_EQ(t.audit_ok, 1);
  EXPECT_EQ(t.unsound, 1) << "the transport trial's plan is not unsound";
  EXPECT_EQ(t.feasible, 2);
  EXPECT_EQ(t.k_h, 3);
  EXPECT_EQ(t.CertifiedOverOracle(), 0.0) << "no oracle-feasible K̄h";
}

TEST(ExperimentSummaryTest, StatsAreTheMedianAndP99OfTheValues) {
  std::vector<double> v;
  for (int i = 1; i <= 200; ++i) v.push_back(i);
  const Stats s = StatsOf(v);
  EXPECT_EQ(s.count, 200);
  EXPECT_DOUBLE_EQ(s.mean, 100.5);
  EXPECT_DOUBLE_EQ(s.max, 200);
  EXPECT_GE(s.median, 100);
  EXPECT_LE(s.median, 101);
  EXPECT_GE(s.p99, 197);
  EXPECT_LE(s.p99, 199);
  EXPECT_EQ(StatsOf({}).count, 0);
}

}  // namespace
}  // namespace triprtd::experiment

namespace triprtd::experiment {
namespace {

Landing At(double target_distance, double reach_distance, double error) {
  Landing l;
  l.point = {0.25 + error, 0.8};
  l.planned = {0.25, 0.8 - 2 * error};
  l.target_distance = target_distance;
  l.reach_distance = reach_distance;
  return l;
}

TEST(ExperimentSummaryTest, LandingsAreCountedBySetAndUnsoundOnesByWhereTheyLanded) {
  ExperimentResult r = testing::Synthetic();
  // planned_fall: its recovered trial landed inside both sets, its planned fall outside X_T.
  r.k_h[0].trials[0].landing = At(-0.01, -0.001, 0.001);
  r.k_h[0].trials[1].landing = At(0.004, 0.02, 0.003);
  // transport: one landing inside X_T but outside X_R; one trial without a heel strike.
  r.k_h[1].trials[1].landing = At(-0.002, 0.005, 0.002);
  const LandingSummary l = Summarise(r).landing;
  EXPECT_EQ(l.trials, 3);
  EXPECT_EQ(l.in_reach, 1);
  EXPECT_EQ(l.in_target, 2);
  EXPECT_DOUBLE_EQ(l.max_outside_reach, 0.02);
  EXPECT_DOUBLE_EQ(l.max_outside_target, 0.004);
  EXPECT_EQ(l.fell_in_target, 0);
  EXPECT_EQ(l.fell_outside_target, 1);
  EXPECT_NEAR(l.error_x.max, 0.003, 1e-15);
  EXPECT_NEAR(l.error_y.median, 0.004, 1e-15);  // of 0.002, 0.004, 0.006
}

}  // namespace
}  // namespace triprtd::experiment
