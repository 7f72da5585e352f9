// The experiment's reports (libs/experiment) on a synthetic result: every trial's cause is
// counted once, the causes add up to the trials, and only falls with the planned knee make a
// plan unsound.
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "triprtd/experiment/experiment.h"

namespace triprtd::experiment {
namespace {

Trial Of(TrialCause cause, bool audit) {
  Trial t;
  t.audit = audit;
  t.cause = cause;
  t.trip_rtd_recovered = cause == TrialCause::kRecovered;
  if (!t.trip_rtd_recovered) t.failure = std::string(ToString(cause)) + " for the test";
  return t;
}

ExperimentResult Synthetic() {
  ExperimentResult r;
  KhResult planned_fall;  // feasible, one audit fell with the plan applied: unsound
  planned_fall.feasible = true;
  planned_fall.trials = {Of(TrialCause::kRecovered, false), Of(TrialCause::kFellPlanned, true)};
  planned_fall.unsound = true;
  KhResult transport;  // feasible, a sampled trial lost its plan on the way: not unsound
  transport.feasible = true;
  transport.k_h_index = 1;
  transport.trials = {Of(TrialCause::kTransport, false), Of(TrialCause::kRecovered, true),
                      Of(TrialCause::kFellNominal, true)};
  KhResult infeasible;  // no plan, no trials
  infeasible.k_h_index = 2;
  r.k_h = {planned_fall, transport, infeasible};
  return r;
}

TEST(ExperimentReportTest, CausesAreNamedForTheReportsKeys) {
  EXPECT_EQ(ToString(TrialCause::kRecovered), "recovered");
  EXPECT_EQ(ToString(TrialCause::kFellPlanned), "fell_planned");
  EXPECT_EQ(ToString(TrialCause::kFellNominal), "fell_nominal_or_fallback");
  EXPECT_EQ(ToString(TrialCause::kTransport), "transport");
}

TEST(ExperimentReportTest, JsonCountsEveryTrialByCauseAndOnlyPlannedFallsAsUnsound) {
  ExperimentSettings settings;
  const nlohmann::json j = nlohmann::json::parse(ReportJson(Synthetic(), settings));
  EXPECT_EQ(j["trial_causes"]["recovered"], 2);
  EXPECT_EQ(j["trial_causes"]["fell_planned"], 1);
  EXPECT_EQ(j["trial_causes"]["fell_nominal_or_fallback"], 1);
  EXPECT_EQ(j["trial_causes"]["transport"], 1);
  int sum = 0;
  for (const auto& [cause, n] : j["trial_causes"].items()) sum += n.get<int>();
  EXPECT_EQ(sum, j["trials"].get<int>() + j["audit_trials"].get<int>()) << "the causes add up to the trials";
  EXPECT_EQ(j["unsound_plans"], 1) << "the transport trial's plan is not unsound";
  EXPECT_EQ(j["feasible_k_h"], 2);
  EXPECT_EQ(j["per_k_h"][1]["trials"][0]["cause"], "transport");
}

TEST(ExperimentReportTest, MarkdownListsEveryFailedTrialWithItsCause) {
  ExperimentSettings settings;
  const std::string md = ReportMarkdown(Synthetic(), settings);
  EXPECT_NE(md.find("| 2 / 1 / 1 / 1 |"), std::string::npos) << md;
  EXPECT_NE(md.find("**unsound plans**"), std::string::npos);
  for (const char* cause : {"fell_planned: fell_planned for the test", "transport: transport for the test",
                            "fell_nominal_or_fallback: fell_nominal_or_fallback for the test"}) {
    EXPECT_NE(md.find(cause), std::string::npos) << cause << "\n" << md;
  }
}

}  // namespace
}  // namespace triprtd::experiment
