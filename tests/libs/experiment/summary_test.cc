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
