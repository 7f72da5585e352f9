// The experiment's reports (tools/experiment/report.h) on a synthetic result: every trial's
// cause is counted once, the causes add up to the trials, and only falls with the planned knee
// make a plan unsound.
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "report.h"
#include "synthetic_result.h"

namespace triprtd::experiment {
namespace {

using testing::Synthetic;

TEST(ExperimentReportTest, JsonCountsEveryTrialByCauseAndOnlyPlannedFallsAsUnsound) {
  ExperimentSettings settings;
  const nlohmann::json j = ReportJson(Synthetic(), settings);
  EXPECT_EQ(j["trial_causes"]["recovered"], 2);
  EXPECT_EQ(j["trial_causes"]["fell_planned"], 1);
  EXPECT_EQ(j["trial_causes"]["fell_nominal_or_fallback"], 1);
  EXPECT_EQ(j["trial_causes"]["transport"], 1);
  int sum = 0;
  for (const auto& [cause, n] : j["trial_causes"].items()) sum += n.get<int>();
  EXPECT_EQ(sum, j["trials"].get<int>() + j["audit_trials"].get<int>())
      << "the causes add up to the trials";
  EXPECT_EQ(j["unsound_plans"], 1) << "the transport trial's plan is not unsound";
  EXPECT_EQ(j["feasible_k_h"], 2);
  EXPECT_EQ(j["per_k_h"][1]["trials"][0]["cause"], "transport");
}

TEST(ExperimentReportTest, MarkdownListsEveryFailedTrialWithItsCause) {
  ExperimentSettings settings;
  const std::string md = ReportMarkdown(Synthetic(), settings);
  EXPECT_NE(md.find("| 2 / 1 / 1 / 1 |"), std::string::npos) << md;
  EXPECT_NE(md.find("**unsound plans**"), std::string::npos);
  for (const char* cause :
       {"fell_planned: fell_planned for the test", "transport: transport for the test",
        "fell_nominal_or_fallback: fell_nominal_or_fallback for the test"}) {
    EXPECT_NE(md.find(cause), std::string::npos) << cause << "\n" << md;
  }
}

TEST(ExperimentReportTest, LandingsAreReportedPerTrialAndInTheirSection) {
  ExperimentResult r = Synthetic();
  Landing outside;  // the unsound trial landed outside X_T
  outside.point = {0.236, 0.86};
  outside.planned = {0.241, 0.848};
  outside.target_distance = 0.0024;
  outside.reach_distance = 0.011;
  r.k_h[0].trials[1].landing = outside;
  const nlohmann::json j = ReportJson(r, ExperimentSettings{});
  EXPECT_EQ(j["landing"]["trials"], 1);
  EXPECT_EQ(j["landing"]["fell_planned_outside_target"], 1);
  EXPECT_DOUBLE_EQ(j["landing"]["max_outside_target"].get<double>(), 0.0024);
  EXPECT_DOUBLE_EQ(j["per_k_h"][0]["trials"][1]["landing"]["point"][0].get<double>(), 0.236);
  EXPECT_TRUE(j["per_k_h"][0]["trials"][0]["landing"].is_null());
  const std::string md = ReportMarkdown(r, ExperimentSettings{});
  EXPECT_NE(md.find("## Where the trials land"), std::string::npos) << md;
  EXPECT_NE(md.find("| 1 | 0 (0.0 %) | 0 (0.0 %) | 0.0110 / 0.0024 | 0 / 1 |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("max 0.0050"), std::string::npos) << md;  // |Δx| = 0.005
}

}  // namespace
}  // namespace triprtd::experiment
