#include "triprtd/biped/hybrid_simulator.h"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "support/biped_fixtures.h"
#include "triprtd/biped/joint_pd_controller.h"
#include "triprtd/biped/phase.h"
#include "triprtd/common/check.h"

namespace triprtd::biped {
namespace {

SimulatorConfig OneStepConfig() {
  SimulatorConfig config;
  config.max_steps = 1;
  config.max_time = 3.0;
  config.sample_interval = 0.002;
  return config;
}

TEST(HybridSimulatorTest, PassiveDynamicsConserveEnergy) {
  const BipedModel model(RabbitParams());
  ZeroTorqueController zero;
  BipedState x0;
  x0.q << 0.05, -0.1, 0.2, -0.3, -0.05;
  x0.qd << -0.5, 0.3, 0.4, -0.2, 0.1;
  const double e0 = model.TotalEnergy(x0);
  BipedState x = x0;
  double worst = 0.0;
  for (int k = 1; k <= 8; ++k) {  // 2 s in 0.25 s pieces, checking along the way
    x = IntegrateSingleSupport(model, x, &zero, 0.25 * (k - 1), 0.25 * k, 1e-12, 1e-12);
    worst = std::max(worst, std::abs(model.TotalEnergy(x) - e0) / std::abs(e0));
  }
  testing::ReportMeasured("passive_energy_max_relative_drift_2s", worst);
  EXPECT_LE(worst, 1e-6);
  // The motion was not trivial: the chain collapsed and swung.
  EXPECT_GT((x.q - x0.q).norm(), 0.5);
}

TEST(HybridSimulatorTest, LocatesHeelStrikeByRootFindingIndependentOfStepSize) {
  const BipedModel model(RabbitParams());
  const BipedState x0 = testing::TextbookPostImpactState(model);
  JointPdController pd(testing::SteppingPdConfig());
  SimulatorConfig coarse = OneStepConfig();
  coarse.max_dt = 5e-2;
  SimulatorConfig fine = OneStepConfig();
  fine.max_dt = 1e-3;
  const SimulationResult a = Simulate(model, x0, &pd, coarse);
  const SimulationResult b = Simulate(model, x0, &pd, fine);
  ASSERT_EQ(a.status, SimulationResult::Status::kCompletedSteps) << a.fall_detail;
  ASSERT_EQ(b.status, SimulationResult::Status::kCompletedSteps) << b.fall_detail;
  ASSERT_EQ(a.steps.size(), 1u);
  const StepRecord& step = a.steps[0];
  testing::ReportMeasured("heel_strike_guard_residual_m", std::abs(step.guard_residual));
  testing::ReportMeasured("heel_strike_time_difference_coarse_fine_s",
                          std::abs(a.steps[0].end_time - b.steps[0].end_time));
  EXPECT_LE(std::abs(step.guard_residual), 1e-9);
  EXPECT_LE(std::abs(SwingFootHeight(model, step.pre_impact.q, true)), 1e-9);
  EXPECT_GT(step.step_length, 0.3);
  EXPECT_TRUE(step.impact_admissible);
  // The event time does not depend on the integrator's step size.
  EXPECT_NEAR(a.steps[0].end_time, b.steps[0].end_time, 1e-7);
  EXPECT_EQ(a.events.front().kind, EventKind::kHeelStrike);
}

TEST(HybridSimulatorTest, DefaultTolerancesMatchATightReference) {
  const BipedModel model(RabbitParams());
  const BipedState x0 = testing::TextbookPostImpactState(model);
  JointPdController pd_default(testing::SteppingPdConfig());
  JointPdController pd_tight(testing::SteppingPdConfig());
  SimulatorConfig tight = OneStepConfig();
  tight.rel_tol = tight.abs_tol = 1e-13;
  const SimulationResult a = Simulate(model, x0, &pd_default, OneStepConfig());
  const SimulationResult b = Simulate(model, x0, &pd_tight, tight);
  ASSERT_EQ(a.steps.size(), 1u);
  ASSERT_EQ(b.steps.size(), 1u);
  const double state_error =
      (a.steps[0].pre_impact.x() - b.steps[0].pre_impact.x()).cwiseAbs().maxCoeff();
  testing::ReportMeasured("default_tolerance_heel_strike_state_error", state_error);
  testing::ReportMeasured("default_tolerance_heel_strike_time_error_s",
                          std::abs(a.steps[0].end_time - b.steps[0].end_time));
  EXPECT_LE(state_error, 1e-6);
  EXPECT_LE(std::abs(a.steps[0].end_time - b.steps[0].end_time), 1e-6);
}

TEST(HybridSimulatorTest, StepRecordHoldsTheImpactMapOfThePreImpactState) {
  const BipedModel model(RabbitParams());
  JointPdController pd(testing::SteppingPdConfig());
  const BipedState x0 = testing::TextbookPostImpactState(model);
  const SimulationResult r = Simulate(model, x0, &pd, OneStepConfig());
  ASSERT_EQ(r.steps.size(), 1u);
  const StepRecord& step = r.steps[0];
  const ImpactResult impact = ApplyImpact(model, step.pre_impact);
  EXPECT_LE((impact.post.q - step.post_impact.q).norm(), 1e-14);
  EXPECT_LE((impact.post.qd - step.post_impact.qd).norm(), 1e-12);
  EXPECT_EQ(step.prosthesis_in_stance, x0.prosthesis_in_stance);
  EXPECT_NE(step.post_impact.prosthesis_in_stance, x0.prosthesis_in_stance);
  EXPECT_EQ(r.final_state.prosthesis_in_stance, step.post_impact.prosthesis_in_stance);
  EXPECT_NEAR(r.final_stance_foot_x, step.step_length, 1e-15);
  EXPECT_GT(step.min_normal_force, 0.0);
  EXPECT_LE(step.max_abs_torque, testing::SteppingPdConfig().torque_limit);
}

TEST(HybridSimulatorTest, PhaseIncreasesMonotonicallyAlongAForwardStep) {
  const BipedModel model(RabbitParams());
  JointPdController pd(testing::SteppingPdConfig());
  const SimulationResult r =
      Simulate(model, testing::TextbookPostImpactState(model), &pd, OneStepConfig());
  ASSERT_EQ(r.status, SimulationResult::Status::kCompletedSteps) << r.fall_detail;
  int checked = 0;
  for (std::size_t i = 1; i < r.samples.size(); ++i) {
    if (r.samples[i].step_index != 0 || r.samples[i - 1].step_index != 0) continue;
    ASSERT_GT(Phase(r.samples[i].x.q), Phase(r.samples[i - 1].x.q)) << "at t = " << r.samples[i].t;
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

TEST(HybridSimulatorTest, SamplesLieOnTheRequestedGrid) {
  const BipedModel model(RabbitParams());
  JointPdController pd(testing::SteppingPdConfig());
  SimulatorConfig config = OneStepConfig();
  config.max_time = 0.2;
  config.sample_interval = 0.01;
  const SimulationResult r = Simulate(model, testing::TextbookPostImpactState(model), &pd, config);
  ASSERT_EQ(r.status, SimulationResult::Status::kTimeLimit);
  ASSERT_EQ(r.samples.size(), 21u);
  for (std::size_t i = 0; i < r.samples.size(); ++i) {
    EXPECT_NEAR(r.samples[i].t, 0.01 * static_cast<double>(i), 1e-12);
  }
  EXPECT_DOUBLE_EQ(r.final_time, 0.2);
}

// Runs from x0 under `controller` and returns the result (it must fall).
SimulationResult RunToFall(const BipedState& x0, Controller* controller,
                           SimulatorConfig config = OneStepConfig()) {
  const BipedModel model(RabbitParams());
  SimulationResult r = Simulate(model, x0, controller, config);
  EXPECT_TRUE(r.fell()) << ToString(r.status);
  EXPECT_TRUE(r.final_state.x().allFinite());
  return r;
}

TEST(HybridSimulatorTest, FallTorsoBeyondLimit) {
  BipedState x0;
  x0.q << 1.3, -1.3, -1.3, -0.2, 0.0;
  ZeroTorqueController zero;
  EXPECT_EQ(RunToFall(x0, &zero).fall_reason, FallReason::kTorsoBeyondLimit);
}

TEST(HybridSimulatorTest, FallHipTooLow) {
  BipedState x0;
  x0.q << 0.0, 1.0, 1.5, -1.5, -2.0;  // deep crouch: hip at 0.43 m
  ZeroTorqueController zero;
  EXPECT_EQ(RunToFall(x0, &zero).fall_reason, FallReason::kHipTooLow);
}

TEST(HybridSimulatorTest, FallPhaseNotIncreasing) {
  BipedState x0;
  x0.q << 0.0, -0.1, 0.1, -0.3, 0.0;  // hip just ahead of the stance foot, swing foot up
  x0.qd << 0.3, 0.0, 0.0, 0.0, 0.0;   // rocking backward: θ̇ = −0.3 rad/s
  JointPdConfig hold;                 // hold this posture
  hold.reference_offset = x0.q.tail<4>();
  JointPdController pd(hold);
  const SimulationResult r = RunToFall(x0, &pd);
  EXPECT_EQ(r.fall_reason, FallReason::kPhaseNotIncreasing) << r.fall_detail;
}

TEST(HybridSimulatorTest, FallStepTooLong) {
  const BipedModel model(RabbitParams());
  JointPdController pd(testing::SteppingPdConfig());
  SimulatorConfig config = OneStepConfig();
  config.fall.nominal_step_time = 0.1;  // limit 0.3 s; this step takes over 0.5 s
  const SimulationResult r = RunToFall(testing::TextbookPostImpactState(model), &pd, config);
  EXPECT_EQ(r.fall_reason, FallReason::kStepTooLong);
  EXPECT_NEAR(r.final_time, 0.3, 0.02);
}

// The stepping PD controller that switches mode at two phases; after the first switch it adds
// a constant torque (a discontinuous control law, like the toe catch's).
class TwoSwitchController final : public Controller {
 public:
  TwoSwitchController(double theta_a, double theta_b) : thetas_{theta_a, theta_b} {}
  Torques Compute(double t, const BipedState& x, const ControlContext& context) override {
    return pd_.Compute(t, x, context) + (mode_ == 1 ? Torques::Constant(3.0) : Torques::Zero());
  }
  double NextSwitchPhase() const override {
    return mode_ < 2 ? thetas_[mode_] : std::numeric_limits<double>::quiet_NaN();
  }
  void OnPhaseSwitch(double t, const BipedState& x, const ControlContext&) override {
    phase_at_switch.push_back(Phase(x.q));
    time_at_switch.push_back(t);
    ++mode_;
  }
  std::vector<double> phase_at_switch, time_at_switch;

 private:
  JointPdController pd_{testing::SteppingPdConfig()};
  double thetas_[2];
  int mode_ = 0;
};

TEST(HybridSimulatorTest, PhaseSwitchesHappenExactlyAtTheirPhase) {
  const BipedModel model(RabbitParams());
  const BipedState x0 = testing::TextbookPostImpactState(model);
  JointPdController pd(testing::SteppingPdConfig());
  const SimulationResult plain = Simulate(model, x0, &pd, OneStepConfig());
  ASSERT_EQ(plain.status, SimulationResult::Status::kCompletedSteps) << plain.fall_detail;
  const double theta0 = Phase(x0.q), theta1 = Phase(plain.steps[0].pre_impact.q);
  const double theta_a = theta0 + 0.3 * (theta1 - theta0),
               theta_b = theta0 + 0.6 * (theta1 - theta0);

  std::vector<double> switch_times[2];
  int run = 0;
  for (double max_dt : {5e-2, 1e-3}) {
    TwoSwitchController controller(theta_a, theta_b);
    SimulatorConfig config = OneStepConfig();
    config.max_dt = max_dt;
    const SimulationResult r = Simulate(model, x0, &controller, config);
    ASSERT_EQ(r.status, SimulationResult::Status::kCompletedSteps) << r.fall_detail;
    ASSERT_EQ(controller.phase_at_switch.size(), 2u);
    EXPECT_NEAR(controller.phase_at_switch[0], theta_a, 1e-9);
    EXPECT_NEAR(controller.phase_at_switch[1], theta_b, 1e-9);
    int logged = 0;
    for (const Event& e : r.events) logged += e.kind == EventKind::kPhaseSwitch;
    EXPECT_EQ(logged, 2);
    // Samples stay on their grid and in time order across the restarts.
    for (size_t i = 1; i < r.samples.size(); ++i) EXPECT_GT(r.samples[i].t, r.samples[i - 1].t);
    switch_times[run++] = controller.time_at_switch;
  }
  testing::ReportMeasured("phase_switch_time_difference_coarse_fine_s",
                          std::abs(switch_times[0][1] - switch_times[1][1]));
  EXPECT_NEAR(switch_times[0][0], switch_times[1][0], 1e-7);
  EXPECT_NEAR(switch_times[0][1], switch_times[1][1], 1e-7);
}

// Sampled-data PD: the stepping PD evaluated at ticks t0 + k·dt and held in between (what a
// 1 kHz embedded tracker does).
class SampledPdController final : public Controller {
 public:
  explicit SampledPdController(double dt) : dt_(dt) {}
  Torques Compute(double, const BipedState&, const ControlContext&) override { return held_; }
  void OnStepStart(double t, const BipedState& x, const ControlContext& context) override {
    Sample(t, x, context);
  }
  double NextSwitchTime() const override { return next_; }
  void OnTimeSwitch(double t, const BipedState& x, const ControlContext& context) override {
    Sample(t, x, context);
  }
  std::vector<double> tick_times;
  std::vector<BipedState> tick_states;
  std::vector<Torques> tick_torques;

 private:
  void Sample(double t, const BipedState& x, const ControlContext& context) {
    held_ = pd_.Compute(t, x, context);
    tick_times.push_back(t);
    tick_states.push_back(x);
    tick_torques.push_back(held_);
    next_ = t0_ + dt_ * static_cast<double>(tick_times.size());
  }
  JointPdController pd_{testing::SteppingPdConfig()};
  double dt_, t0_ = 0.0, next_ = 0.0;
  Torques held_ = Torques::Zero();
};

class ConstantTorque final : public Controller {
 public:
  explicit ConstantTorque(const Torques& u) : u_(u) {}
  Torques Compute(double, const BipedState&, const ControlContext&) override { return u_; }

 private:
  Torques u_;
};

TEST(HybridSimulatorTest, ControlTicksSampleTheExactStateAndHoldTheInput) {
  const BipedModel model(RabbitParams());
  const BipedState x0 = testing::TextbookPostImpactState(model);
  SimulatorConfig config = OneStepConfig();
  config.rel_tol = config.abs_tol = 1e-10;
  // At 1 ms this PD (kd up to 40 N·m·s/rad on links of ~0.01 kg·m² effective inertia) is
  // unstable as a sampled-data law — kd·dt/I > 2 — and the robot falls: a real effect of
  // sampling, not of the simulator. 0.25 ms is inside the stable range.
  SampledPdController sampled(2.5e-4);
  const SimulationResult r = Simulate(model, x0, &sampled, config);
  ASSERT_EQ(r.status, SimulationResult::Status::kCompletedSteps)
      << ToString(r.fall_reason) << ": " << r.fall_detail << " at " << r.final_time << " after "
      << sampled.tick_times.size() << " ticks, last " << sampled.tick_times.back();
  // One tick per 0.25 ms up to heel strike, exactly on the grid, none logged as an event.
  const double strike = r.steps[0].end_time;
  ASSERT_EQ(sampled.tick_times.size(), static_cast<size_t>(std::floor(strike / 2.5e-4)) + 1);
  for (size_t k = 0; k < sampled.tick_times.size(); ++k) {
    EXPECT_NEAR(sampled.tick_times[k], 2.5e-4 * static_cast<double>(k), 1e-15);
  }
  for (const Event& e : r.events) EXPECT_NE(e.kind, EventKind::kPhaseSwitch);
  // Oracle: from each sampled state, integrate to the next tick independently with the held
  // torque; the simulator's state there agrees to the integration tolerance (the walk is
  // unstable, so whole-run comparisons would only measure error growth).
  double worst = 0.0;
  for (size_t k = 0; k + 1 < sampled.tick_times.size(); ++k) {
    ConstantTorque hold(sampled.tick_torques[k]);
    const BipedState x =
        IntegrateSingleSupport(model, sampled.tick_states[k], &hold, sampled.tick_times[k],
                               sampled.tick_times[k + 1], 1e-12, 1e-12);
    worst = std::max({worst, (x.q - sampled.tick_states[k + 1].q).cwiseAbs().maxCoeff(),
                      (x.qd - sampled.tick_states[k + 1].qd).cwiseAbs().maxCoeff()});
  }
  testing::ReportMeasured("sampled_state_vs_independent_tick_integration_max_abs", worst);
  EXPECT_LT(worst, 1e-8);
  // As dt shrinks the sampled step approaches the continuous one (first order in dt).
  JointPdController pd(testing::SteppingPdConfig());
  const SimulationResult continuous = Simulate(model, x0, &pd, config);
  ASSERT_EQ(continuous.status, SimulationResult::Status::kCompletedSteps);
  double previous = std::numeric_limits<double>::infinity();
  for (double dt : {5e-4, 2.5e-4, 1.25e-4}) {
    SampledPdController c(dt);
    const SimulationResult s = Simulate(model, x0, &c, config);
    ASSERT_EQ(s.status, SimulationResult::Status::kCompletedSteps) << s.fall_detail;
    const double d = std::abs(s.steps[0].end_time - continuous.steps[0].end_time);
    testing::ReportMeasured(
        "sampled_vs_continuous_strike_time_difference_s_dt_" + std::to_string(dt), d);
    EXPECT_LT(d, previous);
    previous = d;
  }
}

TEST(HybridSimulatorTest, FrictionUtilisationAsksForAFrictionMargin) {
  const BipedModel model(RabbitParams());
  const BipedState x0 = testing::TextbookPostImpactState(model);
  JointPdController pd(testing::SteppingPdConfig());
  SimulatorConfig full = OneStepConfig();
  const SimulationResult ok = Simulate(model, x0, &pd, full);
  ASSERT_EQ(ok.status, SimulationResult::Status::kCompletedSteps) << ok.fall_detail;
  // The largest |Ft|/Fn the step used, from its samples.
  double used = 0.0;
  for (const Sample& s : ok.samples) {
    if (s.step_index != 0) continue;  // the post-impact sample belongs to the next step
    const Vec5 qdd = model.ForwardDynamics(s.x.q, s.x.qd, s.u, true);
    const Vec2 f = model.StanceGroundReaction(s.x.q, s.x.qd, qdd, true);
    used = std::max(used, std::abs(f.x()) / f.y());
  }
  SimulatorConfig strict = full;
  strict.fall.friction_utilisation = 0.9 * used / model.params().friction_coefficient;
  const SimulationResult slipped = Simulate(model, x0, &pd, strict);
  EXPECT_EQ(slipped.fall_reason, FallReason::kInadmissibleContact);
  EXPECT_NE(slipped.fall_detail.find("slips"), std::string::npos) << slipped.fall_detail;
  strict.fall.friction_utilisation = 0.0;
  EXPECT_THROW(strict.Validate(), ContractViolation);
  strict.fall.friction_utilisation = 1.5;
  EXPECT_THROW(strict.Validate(), ContractViolation);
}

TEST(HybridSimulatorTest, FallSwingFootScuffWhileGuardMasked) {
  BipedState x0;
  x0.q << 0.0, -0.3, 0.2, 0.0, 0.0;  // swing foot 2 cm below ground, guard still masked
  ZeroTorqueController zero;
  EXPECT_EQ(RunToFall(x0, &zero).fall_reason, FallReason::kSwingFootScuff);
}

TEST(HybridSimulatorTest, FallStanceFootUnloads) {
  // Upright, vaulting over the stance foot so fast (ω² r > g) that the foot would have to
  // pull on the ground.
  BipedState x0;
  x0.q << 0.0, 0.0, 0.0, -0.3, 0.0;
  x0.qd << -4.0, 0.0, 0.0, 0.0, 0.0;
  ZeroTorqueController zero;
  const SimulationResult r = RunToFall(x0, &zero);
  EXPECT_EQ(r.fall_reason, FallReason::kInadmissibleContact);
  EXPECT_NE(r.fall_detail.find("unloads"), std::string::npos) << r.fall_detail;
}

// Walks like the stepping controller, then returns NaN torques from t = 0.1 s on.
class NanAfterController final : public Controller {
 public:
  Torques Compute(double t, const BipedState& x, const ControlContext& context) override {
    if (t > 0.1) return Torques::Constant(std::numeric_limits<double>::quiet_NaN());
    return pd_.Compute(t, x, context);
  }

 private:
  JointPdController pd_{testing::SteppingPdConfig()};
};

TEST(HybridSimulatorTest, IntegratorFailureIsReportedNeverNaN) {
  const BipedModel model(RabbitParams());
  NanAfterController nan_controller;
  const SimulationResult r = RunToFall(testing::TextbookPostImpactState(model), &nan_controller);
  EXPECT_EQ(r.fall_reason, FallReason::kIntegratorFailure);
  EXPECT_LE(r.final_time, 0.1 + 1e-2);
}

TEST(HybridSimulatorTest, NanInitialStateThrowsNamingTheCoordinate) {
  const BipedModel model(RabbitParams());
  ZeroTorqueController zero;
  BipedState x0;
  x0.q[kSwingHip] = std::numeric_limits<double>::quiet_NaN();
  try {
    Simulate(model, x0, &zero, OneStepConfig());
    FAIL() << "no throw";
  } catch (const ContractViolation& e) {
    EXPECT_NE(std::string(e.what()).find("q_h3_swing_hip"), std::string::npos) << e.what();
  }
  x0.q[kSwingHip] = 0.0;
  x0.qd[kTorso] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(Simulate(model, x0, &zero, OneStepConfig()), ContractViolation);
}

TEST(HybridSimulatorTest, InvalidConfigThrowsNamingTheField) {
  const BipedModel model(RabbitParams());
  ZeroTorqueController zero;
  SimulatorConfig config = OneStepConfig();
  config.guard_tolerance = 1e-6;  // the contract is ≤ 1e-9 m
  try {
    Simulate(model, BipedState{}, &zero, config);
    FAIL() << "no throw";
  } catch (const ContractViolation& e) {
    EXPECT_NE(std::string(e.what()).find("guard_tolerance"), std::string::npos);
  }
}

}  // namespace
}  // namespace triprtd::biped
