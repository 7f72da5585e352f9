#pragma once
/// Shared helpers for gait tests: the seed guess the gait library starts from.

#include "support/biped_fixtures.h"
#include "triprtd/biped/joint_pd_controller.h"
#include "triprtd/gait/gait_library.h"

namespace triprtd::testing {

/// The PD-walking simulation of deploy/config/simulate_demo.yaml (same numbers), 10 steps.
inline biped::SimulationResult DemoWalk(const biped::BipedModel& model) {
  biped::BipedState pre;
  pre.q = TextbookImpactConfiguration();
  pre.qd << -1.2, 0, 0, 0, 0;
  biped::JointPdConfig pd;
  pd.kp.setConstant(350);
  pd.kd.setConstant(50);
  pd.reference_offset << 0.225, 0.555, -0.65, -0.05;
  pd.reference_slope << -1.0, 0.2, 1.6, 0.0;
  pd.torque_limit = 100;
  biped::JointPdController controller(pd);
  biped::SimulatorConfig config;
  config.max_steps = 10;
  config.sample_interval = 0.002;
  return biped::Simulate(model, biped::ApplyImpact(model, pre).post, &controller, config);
}

/// Bézier fit of the demo walk's last step.
inline gait::GaitGuess SeedGuess(const biped::BipedModel& model) {
  const biped::SimulationResult walk = DemoWalk(model);
  EXPECT_EQ(walk.steps.size(), 10u);
  Result<gait::GaitGuess> guess = gait::GuessFromSimulatedStep(walk, 9);
  EXPECT_TRUE(guess.has_value()) << guess.error().message;
  return *guess;
}

}  // namespace triprtd::testing
