#include "triprtd/gait/gait_optimizer.h"

#include <gtest/gtest.h>

#include "support/gait_fixtures.h"
#include "triprtd/biped/phase.h"
#include "triprtd/common/check.h"
#include "triprtd/gait/gait_analysis.h"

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
  EXPECT_LE(analysis->gait_to_fixed_point, 1e-4);  // one step from the gait returns to it
  EXPECT_LE(analysis->fixed_point_residual, 1e-8);
  EXPECT_LT(analysis->spectral_radius, 1.0);
  EXPECT_TRUE(analysis->phase_monotonic);
  EXPECT_TRUE(analysis->perturbations_converged)
      << analysis->perturbed_distance_plus << ", " << analysis->perturbed_distance_minus;
  EXPECT_LE(analysis->max_abs_torque, design.torque_limit);
  EXPECT_GT(analysis->min_normal_force, 0.0);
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
            std::string::npos) << solution.error().message;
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
