#include "triprtd/gait/gait_optimizer.h"

#include <fstream>

#include <gtest/gtest.h>

#include "support/gait_fixtures.h"
#include "triprtd/biped/phase.h"
#include "triprtd/common/check.h"
#include "triprtd/gait/gait_analysis.h"
#include "triprtd/gait/gait_io.h"

namespace triprtd::gait {
namespace {

TEST(GaitOptimizerTest, SolvesAGaitThatPassesEveryCheckOnTheFullModel) {
  const biped::BipedModel model(biped::RabbitParams());
  GaitDesign design;
  design.step_length = 0.44;
  Result<GaitSolution> solution = OptimizeGait(model, design, testing::SeedGuess(model));
  ASSERT_TRUE(solution.has_value()) << solution.error().message;
  const Gait& gait = solution->gait;
  EXPECT_EQ(solution->report.status, "Solve_Succeeded");
  EXPECT_LE(solution->report.max_constraint_violation, 1e-6);
  EXPECT_GT(gait.theta_minus, gait.theta_plus);
  EXPECT_LT(gait.zero_dynamics_multiplier, 1.0);
  // The gait's step length and touchdown, on the full kinematics.
  const GaitReference pre = gait.ReferenceAt(gait.theta_minus);
  const biped::Vec2 foot = model.Position(biped::Point::kSwingFoot, pre.q, true);
  EXPECT_NEAR(foot.x(), 0.44, 1e-6);
  EXPECT_NEAR(foot.y(), 0.0, 1e-6);

  Result<GaitAnalysis> analysis = AnalyzeGait(model, gait, AnalysisSettings{});
  ASSERT_TRUE(analysis.has_value()) << analysis.error().message;
  testing::ReportMeasured("gait_0.44_hzd_fixed_point_vs_closed_loop_scaled",
                          analysis->gait_to_fixed_point);
  testing::ReportMeasured("gait_0.44_spectral_radius", analysis->spectral_radius);
  testing::ReportMeasured("gait_0.44_one_step_residual_scaled", analysis->gait_step_residual);
  EXPECT_LE(analysis->gait_step_residual, 1e-4);  // one step from the gait returns to it
  EXPECT_LE(analysis->gait_to_fixed_point, 1e-4);
  EXPECT_LE(analysis->fixed_point_residual, 1e-8);
  EXPECT_LT(analysis->spectral_radius, 1.0);
  EXPECT_TRUE(analysis->phase_monotonic);
  EXPECT_TRUE(analysis->perturbations_converged)
      << analysis->perturbed_distance_plus << ", " << analysis->perturbed_distance_minus;
  EXPECT_LE(analysis->max_abs_torque, design.torque_limit);
  EXPECT_GT(analysis->min_normal_force, 0.0);
}

TEST(GaitOptimizerTest, LibraryFileRoundTripsAndRejectsCorruption) {
  const biped::BipedModel model(biped::RabbitParams());
  GaitDesign design;
  design.step_length = 0.44;
  Result<GaitSolution> solution = OptimizeGait(model, design, testing::SeedGuess(model));
  ASSERT_TRUE(solution.has_value()) << solution.error().message;
  GaitEntry ok;
  ok.step_length = 0.44;
  ok.ok = true;
  ok.report = solution->report;
  ok.gait = solution->gait;
  GaitEntry failed;
  failed.step_length = 2.0;
  failed.error = "no gait found for step length 2 m";
  const auto file = std::filesystem::temp_directory_path() / "triprtd_gaits_roundtrip.json";
  ASSERT_TRUE(SaveGaitLibrary(file, "rabbit", {ok, failed}).has_value());
  Result<std::vector<Gait>> loaded = LoadGaitLibrary(file);
  ASSERT_TRUE(loaded.has_value()) << loaded.error().message;
  ASSERT_EQ(loaded->size(), 1u);  // only gaits that passed
  EXPECT_EQ((*loaded)[0].alpha, ok.gait.alpha);
  EXPECT_EQ((*loaded)[0].feedforward.size(), ok.gait.feedforward.size());
  EXPECT_DOUBLE_EQ((*loaded)[0].zeta_plus, ok.gait.zeta_plus);

  std::ofstream(file) << "{\"format\": \"triprtd.gaits\", \"format_version\": 1, \"gaits\": "
                         "[{\"ok\": true, \"gait\": {\"step_length\": 0.4}}]}";
  Result<std::vector<Gait>> bad = LoadGaitLibrary(file);
  ASSERT_FALSE(bad.has_value());
  EXPECT_NE(bad.error().message.find("gaits[0]"), std::string::npos) << bad.error().message;
  std::ofstream(file) << "{ truncated";
  EXPECT_FALSE(LoadGaitLibrary(file).has_value());
  std::filesystem::remove(file);
}

TEST(GaitOptimizerTest, InfeasibleTorqueBoundGivesAClearNoGaitReport) {
  const biped::BipedModel model(biped::RabbitParams());
  GaitDesign design;
  design.step_length = 0.44;
  design.torque_limit = 1.0;
  design.ipopt_max_iter = 300;
  Result<GaitSolution> solution = OptimizeGait(model, design, testing::SeedGuess(model));
  ASSERT_FALSE(solution.has_value());
  EXPECT_NE(solution.error().message.find("no gait found for step length 0.44 m"),
            std::string::npos)
      << solution.error().message;
  EXPECT_NE(solution.error().message.find("Ipopt status"), std::string::npos);
}

TEST(GaitOptimizerTest, TwoMetreStepGivesAClearNoGaitReport) {
  const biped::BipedModel model(biped::RabbitParams());
  GaitDesign design;
  design.step_length = 2.0;  // longer than both legs together
  design.ipopt_max_iter = 300;
  Result<GaitSolution> solution = OptimizeGait(model, design, testing::SeedGuess(model));
  ASSERT_FALSE(solution.has_value());
  EXPECT_NE(solution.error().message.find("no gait found for step length 2 m"), std::string::npos)
      << solution.error().message;
}

TEST(GaitOptimizerTest, InvalidDesignThrowsNamingTheField) {
  const biped::BipedModel model(biped::RabbitParams());
  GaitDesign design;
  design.grid_intervals = 1;
  EXPECT_THROW(OptimizeGait(model, design, GaitGuess{}), ContractViolation);
}

}  // namespace
}  // namespace triprtd::gait
