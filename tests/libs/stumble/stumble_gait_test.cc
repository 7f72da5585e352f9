// The toe catch, the recovery search and the fits on a real gait (tests/fixtures/gait_0439.json,
// the 0.439 m gait of the library), with the settings of deploy/config/offline.yaml at that
// step length.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>

#include "support/biped_fixtures.h"
#include "support/stumble_fixtures.h"
#include "triprtd/biped/phase.h"
#include "triprtd/common/check.h"
#include "triprtd/gait/gait_io.h"
#include "triprtd/stumble/recovery_library.h"
#include "triprtd/stumble/stumble_fits.h"
#include "triprtd/stumble/stumble_io.h"
#include "triprtd/targetset/target_set.h"

namespace triprtd::stumble {
namespace {

using biped::Point;

class StumbleOnGait : public ::testing::Test {
 protected:
  void SetUp() override {
    Result<gait::Gait> gait = testing::Gait0439();
    ASSERT_TRUE(gait) << gait.error().message;
    gait_ = *gait;
    config_ = testing::ToeCatchAt0439();
  }
  const biped::BipedModel model_{biped::RabbitParams()};
  gait::Gait gait_;
  ToeCatchConfig config_;
};

TEST_F(StumbleOnGait, CatchStartsAndEndsAtItsPhasesAndSlowsTheCaughtFoot) {
  StumbleRunSettings run;
  run.sample_interval = 0.001;
  const KneeVelocityPlan plan{5.0 / 9.0,
                              2.0 / 9.0};  // the library's plan at this step length, k = 5/9
  const StumbleOutcome caught =
      SimulateStumble(model_, gait_, config_, StumbleSpec::Planned(5.0 / 9.0, plan), run);
  ASSERT_TRUE(caught.completed_stumble_step) << caught.failure;
  const auto theta_at = [&](double s) {
    return gait_.theta_plus + s * (gait_.theta_minus - gait_.theta_plus);
  };
  EXPECT_NEAR(biped::Phase(caught.onset_state.q), theta_at(0.6), 1e-9);
  // During the catch the foot stays near where it was caught, and no heel strike happens.
  const biped::Vec2 caught_at = model_.Position(Point::kSwingFoot, caught.onset_state.q, true);
  double drift = 0.0;
  for (const biped::Sample& s : caught.result.samples) {
    if (s.t < caught.times.onset || s.t > caught.times.release) continue;
    drift = std::max(drift, (model_.Position(Point::kSwingFoot, s.x.q, true) - caught_at).norm());
  }
  for (const biped::Event& e : caught.result.events) {
    if (e.kind == biped::EventKind::kHeelStrike) {
      EXPECT_GT(e.time, caught.times.release);
    }
  }
  // Against the unperturbed step: the foot the nominal controller would have carried forward.
  ToeCatchConfig free_foot = config_;
  free_foot.hold_torque_limit = 1e-9;
  const StumbleOutcome free_run =
      SimulateStumble(model_, gait_, free_foot, StumbleSpec::Planned(5.0 / 9.0, plan), run);
  double free_travel = 0.0;
  for (const biped::Sample& s : free_run.result.samples) {
    if (s.t < free_run.times.onset || s.t > free_run.times.release) continue;
    free_travel =
        std::max(free_travel, (model_.Position(Point::kSwingFoot, s.x.q, true) - caught_at).norm());
  }
  // The torque-limited hold slows the foot but does not pin it: at the library's 5.6 N·m the
  // foot still moves most of its uncaught distance (a pinning hold admits no recovery here;
  // see the stumbles section of deploy/config/offline.yaml).
  testing::ReportMeasured("swing foot drift during the catch [m]", drift);
  testing::ReportMeasured("swing foot travel over the same phases, uncaught [m]", free_travel);
  EXPECT_LT(drift, free_travel);
}

TEST_F(StumbleOnGait, LibraryPlanRecoversAndTheNominalKneeDoesNot) {
  StumbleRunSettings run;
  run.friction_utilisation = 0.9;  // as the library (deploy/config/offline.yaml)
  const StumbleOutcome planned =
      SimulateStumble(model_, gait_, config_,
                      StumbleSpec::Planned(5.0 / 9.0, KneeVelocityPlan{5.0 / 9.0, 2.0 / 9.0}), run);
  EXPECT_TRUE(planned.recovered) << planned.failure;
  const StumbleOutcome nominal =
      SimulateStumble(model_, gait_, config_, StumbleSpec::Nominal(5.0 / 9.0), run);
  EXPECT_FALSE(nominal.recovered);
  EXPECT_THROW(SimulateStumble(model_, gait_, config_, StumbleSpec::Nominal(1.2), run),
               ContractViolation);
  EXPECT_THROW(FinalSwingConfiguration(model_, gait_, config_, -0.1), ContractViolation);
}

TEST_F(StumbleOnGait, AKneeReferenceIsTrackedLikeTheEquivalentPlan) {
  // A constant-velocity plan and the same reference given as a function must give the same run.
  const double v = 0.4;
  StumbleRunSettings run;
  const StumbleOutcome planned = SimulateStumble(
      model_, gait_, config_, StumbleSpec::Planned(0.5, KneeVelocityPlan{v, v}), run);
  auto start = std::make_shared<std::pair<double, double>>(-1.0, 0.0);  // onset time, knee angle
  const StumbleOutcome tracked = SimulateStumble(
      model_, gait_, config_,
      StumbleSpec::Tracking(0.5,
                            [start, v](double t, const biped::BipedState& x, double* rate) {
                              if (start->first < 0)
                                *start = {t, x.q[biped::kStanceKnee]};  // first call: the catch
                              *rate = v;
                              return start->second + v * (t - start->first);
                            }),
      run);
  ASSERT_TRUE(planned.completed_stumble_step) << planned.failure;
  EXPECT_EQ(planned.recovered, tracked.recovered);
  // The two references agree to rounding; the adaptive integrator (tolerance 1e-8) turns that
  // into differences of its own tolerance's order, not more.
  EXPECT_LT((planned.pre_impact.x() - tracked.pre_impact.x()).norm(), 1e-6);
  EXPECT_NEAR(planned.times.strike, tracked.times.strike, 1e-8);
}

// At 0.467 m (tests/fixtures/gait_0467.json) many knee plans slip during the stumble step.
TEST(TargetSetLabels, CountSlipsDuringTheStumbleStep) {
  const biped::BipedModel model{biped::RabbitParams()};
  Result<std::vector<gait::Gait>> gaits =
      gait::LoadGaitLibrary(testing::SourceDir() / "tests" / "fixtures" / "gait_0467.json");
  Result<std::vector<StepLengthFit>> fits =
      LoadFits(testing::SourceDir() / "tests" / "fixtures" / "fits_rabbit.json");
  ASSERT_TRUE(gaits && fits);
  const StepLengthFit& fit = (*fits)[6];
  ASSERT_NEAR(fit.step_length, (*gaits)[0].step_length, 1e-9);
  targetset::TargetSetSettings heel_strike_only, with_step;
  with_step.check_stumble_step = true;
  // offline.yaml at 0.467 m (index 6 of 10): hold and retraction interpolated between the ends.
  with_step.toe_catch.base_of_support_range = 0.05;
  with_step.toe_catch.recovery_time_fraction = 0.15;
  with_step.toe_catch.hold_torque_limit = 10.0 + (2.0 - 10.0) * 6.0 / 9.0;
  with_step.toe_catch.retraction_rate = 1.0 - 6.0 / 9.0;
  with_step.toe_catch.torso_kp = with_step.toe_catch.torso_kd = 0.0;
  int flipped = 0, checked = 0;
  for (int i = 0; i <= 5; ++i) {
    for (int j = 0; j <= 5; ++j) {
      const double k_h = i / 5.0, k_p = j / 5.0;
      if (!targetset::LabelSample(model, (*gaits)[0], fit, k_h, k_p, heel_strike_only).success)
        continue;
      ++checked;
      const targetset::LabelledSample b =
          targetset::LabelSample(model, (*gaits)[0], fit, k_h, k_p, with_step);
      if (b.success) continue;
      ++flipped;
      EXPECT_NE(b.failure.find("stumble step with this knee"), std::string::npos) << b.failure;
    }
  }
  testing::ReportMeasured("heel-strike successes checked", checked);
  testing::ReportMeasured("of them failing in the stumble step", flipped);
  // The check only removes successes, and here it finds slips the heel-strike label cannot see.
  EXPECT_GT(checked, 0);
  EXPECT_GT(flipped, 0);
}

TEST_F(StumbleOnGait, FinalConfigurationsSpanTheBaseOfSupport) {
  const FinalConfiguration narrow = FinalSwingConfiguration(model_, gait_, config_, 0.0);
  const FinalConfiguration wide = FinalSwingConfiguration(model_, gait_, config_, 1.0);
  // The gait's heel strike meets its step length to the optimiser's tolerance, not exactly.
  EXPECT_NEAR(narrow.step_length, gait_.step_length * 0.95, 1e-9);
  EXPECT_NEAR(wide.step_length, gait_.step_length * 1.05, 1e-9);
  // The swing leg alone covers half the change: foot x relative to the hip.
  biped::Vec5 q = gait_.ReferenceAt(gait_.theta_minus).q;
  auto reach = [&](double swing_hip) {
    q[biped::kSwingHip] = swing_hip;
    return model_.Position(Point::kSwingFoot, q, true).x() -
           model_.Position(Point::kHip, q, true).x();
  };
  EXPECT_NEAR(reach(wide.swing_hip) - reach(narrow.swing_hip),
              0.5 * (wide.step_length - narrow.step_length), 1e-9);
}

// A small library (4 configurations, 7×7 knee grid) is enough to exercise the search, the fits
// and their conversions.
class SmallLibrary : public StumbleOnGait {
 protected:
  void SetUp() override {
    StumbleOnGait::SetUp();
    KneeSearchSettings search;
    search.grid = 7;
    search.configurations = 4;
    recoveries_ = BuildRecoveries(model_, gait_, 0, config_, StumbleRunSettings{}, search);
  }
  StepLengthRecoveries recoveries_;
};

TEST_F(SmallLibrary, SearchFindsRecoveringPlansAndTheFitReproducesThem) {
  ASSERT_EQ(recoveries_.trials.size(), 4u);
  for (const RecoveryTrial& t : recoveries_.trials)
    EXPECT_TRUE(t.outcome.recovered) << t.k << ": " << t.outcome.failure;
  Result<StepLengthFit> fit = FitStepLength(model_, recoveries_);
  ASSERT_TRUE(fit) << fit.error().message;
  EXPECT_EQ(fit->fit_trials, (std::vector<int>{0, 3}));
  // q̃(0) = 0; the fitted trials' durations come back exactly from the affine time scales
  // (two trials, two coefficients); the held-out ones only approximately (reported).
  EXPECT_LT(fit->Offset(0.0, 0.3, 0.7).norm(), 1e-15);
  double held_out_duration_error = 0.0;
  for (int j = 0; j < 4; ++j) {
    const RecoveryTrial& t = recoveries_.trials[j];
    const StumbleTimes& times = t.outcome.times;
    const double error = std::abs(fit->TimeAt(1.0, t.k) - (times.strike - times.onset));
    if (j % kFitEvery == 0) {
      EXPECT_LT(error, 1e-9) << t.k;
      EXPECT_NEAR(fit->TimeAt(0.5, t.k), times.release - times.onset, 1e-9) << t.k;
    } else {
      held_out_duration_error = std::max(held_out_duration_error, error);
    }
  }
  testing::ReportMeasured("held-out step duration error, 2-trial fit [s]", held_out_duration_error);
  // Heel strike of the fitted trajectory near the simulated one.
  for (double e : fit->heel_strike_error) EXPECT_LT(e, 0.02);
  // θ → τ inverts τ → θ.
  for (double tau : {0.1, 0.45, 0.55, 0.9}) {
    const double theta = biped::Phase(fit->StateAt(tau, 0.4, 0.6).q);
    EXPECT_NEAR(fit->TauAtPhase(theta, 0.4, 0.6), tau, 1e-9);
  }
  // State velocity: the τ-derivative of the fitted position times dτ/dt (central differences).
  const double h = 1e-6;
  for (double tau : {0.2, 0.8}) {
    const biped::Vec5 fd =
        (fit->Offset(tau + h, 0.4, 0.6) - fit->Offset(tau - h, 0.4, 0.6)) / (2 * h);
    EXPECT_LT((fd * fit->TauRate(tau, 0.4) - fit->StateAt(tau, 0.4, 0.6).qd).norm(), 1e-6);
  }
  EXPECT_THROW(fit->Offset(0.5, 1.6, 0.5), ContractViolation);
  EXPECT_THROW(fit->StateAt(0.5, 0.5, -0.6), ContractViolation);
  EXPECT_THROW(fit->StateAt(1.1, 0.5, 0.5), ContractViolation);

  // The target-set coordinate v_com,x per unit τ is d(p_com,x)/dτ along the fit.
  const biped::Vec5 q0 = fit->onset_state.q;
  const auto com_x = [&](double tau) {
    return model_.Position(Point::kCom, q0 + fit->Offset(tau, 0.4, 0.6), true).x();
  };
  const targetset::Point2 point = targetset::TargetCoordinates(
      model_, q0 + fit->Offset(0.9, 0.4, 0.6), fit->VelocityPerTau(0.9, 0.4, 0.6), true);
  EXPECT_NEAR(point.y(), (com_x(0.9 + h) - com_x(0.9 - h)) / (2 * h), 1e-6);
  EXPECT_THROW(
      targetset::LabelSample(model_, gait_, *fit, 1.5, 0.5, targetset::TargetSetSettings{}),
      ContractViolation);

  // fits.json round trip; a damaged file is refused with its name.
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / "triprtd_fits_test.json";
  ASSERT_TRUE(SaveFits(file, "hash", {*fit}));
  Result<std::vector<StepLengthFit>> loaded = LoadFits(file);
  ASSERT_TRUE(loaded) << loaded.error().message;
  for (int i = 0; i < biped::kNq; ++i) {
    EXPECT_EQ((*loaded)[0].joints[i].during, fit->joints[i].during);
    EXPECT_EQ((*loaded)[0].joints[i].after, fit->joints[i].after);
  }
  std::filesystem::resize_file(file, std::filesystem::file_size(file) / 2);
  Result<std::vector<StepLengthFit>> truncated = LoadFits(file);
  ASSERT_FALSE(truncated);
  EXPECT_NE(truncated.error().message.find("triprtd_fits_test.json"), std::string::npos);
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace triprtd::stumble
