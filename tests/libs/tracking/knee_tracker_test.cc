// The knee tracker (eq. 8) on the library's fits (tests/fixtures/fits_rabbit.json) and the
// 0.439 m gait (tests/fixtures/gait_0439.json): the θ-parameterised reference against the fit
// it comes from, the PD law, the envelope, and sampled against continuous tracking.
#include "triprtd/tracking/knee_tracker.h"

#include <gtest/gtest.h>

#include "support/biped_fixtures.h"
#include "support/stumble_fixtures.h"
#include "triprtd/biped/phase.h"
#include "triprtd/common/check.h"
#include "triprtd/gait/gait_io.h"
#include "triprtd/stumble/stumble_io.h"

namespace triprtd::tracking {
namespace {

class KneeTrackerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::filesystem::path dir = testing::SourceDir() / "tests" / "fixtures";
    Result<std::vector<gait::Gait>> gaits = gait::LoadGaitLibrary(dir / "gait_0439.json");
    Result<std::vector<stumble::StepLengthFit>> fits = stumble::LoadFits(dir / "fits_rabbit.json");
    ASSERT_TRUE(gaits && fits);
    gait_ = (*gaits)[0];
    for (const stumble::StepLengthFit& f : *fits) {
      if (std::abs(f.step_length - gait_.step_length) < 1e-9) fit_ = f;
    }
    ASSERT_NEAR(fit_.step_length, gait_.step_length, 1e-9) << "no fit for the fixture gait";
    config_ = testing::ToeCatchAt0439();
  }
  const biped::BipedModel model_{biped::RabbitParams()};
  gait::Gait gait_;
  stumble::StepLengthFit fit_;
  stumble::ToeCatchConfig config_;
};

// Along the fit's own motion (k_h = k_h_model), the θ-parameterised reference is the fit's knee
// angle and rate at the same τ: θ → τ inverts τ → θ.
TEST_F(KneeTrackerTest, ReferenceOnTheFitsOwnMotionIsTheFit) {
  double worst_q = 0.0, worst_rate = 0.0;
  for (double k_p : {0.0, 0.3, 1.0}) {
    const KneeTrajectory trajectory(fit_, 0.5, k_p);
    for (int i = 1; i < 20; ++i) {
      const double tau = i / 20.0;
      const biped::BipedState x = fit_.StateAt(tau, 0.5, k_p);
      const KneeReference r = trajectory.At(x);
      EXPECT_NEAR(r.tau, tau, 1e-7);
      worst_q = std::max(worst_q, std::abs(r.q - x.q[biped::kStanceKnee]));
      worst_rate = std::max(worst_rate, std::abs(r.rate - x.qd[biped::kStanceKnee]));
      const KneeReference by_tau = trajectory.AtTau(tau);
      EXPECT_NEAR(by_tau.q, x.q[biped::kStanceKnee], 1e-12);
      EXPECT_NEAR(by_tau.rate, x.qd[biped::kStanceKnee], 1e-9);
    }
  }
  testing::ReportMeasured("reference_vs_fit_knee_angle_max_abs_rad", worst_q);
  testing::ReportMeasured("reference_vs_fit_knee_rate_max_abs_rad_s", worst_rate);
  EXPECT_LT(worst_q, 1e-6);
  EXPECT_LT(worst_rate, 1e-5);
  EXPECT_THROW(KneeTrajectory(fit_, 0.5, 1.2), ContractViolation);
  EXPECT_THROW(KneeTrajectory(fit_, -0.1, 0.5), ContractViolation);
}

// Anchored at another onset q0, the reference is the fit's motion from q0 (q0 + Δq̃(τ), the
// trajectory X_R is composed from): along that motion it returns its knee angle at the same
// τ; anchored at the fit's own onset it is the unanchored trajectory to the bit.
TEST_F(KneeTrackerTest, AnchoredAtAnOnsetTheReferenceIsTheFitFromThere) {
  const KneeTrajectory trajectory(fit_, 0.5, 0.3);
  biped::Vec5 q0 = fit_.onset_state.q;
  q0 += biped::Vec5(0.01, -0.015, 0.02, -0.01, 0.012);
  const KneeTrajectory anchored = trajectory.AnchoredAt(q0);
  const KneeTrajectory same = trajectory.AnchoredAt(fit_.onset_state.q);
  for (int i = 1; i < 20; ++i) {
    const double tau = i / 20.0;
    biped::BipedState x = fit_.StateAt(tau, 0.5, 0.3);
    EXPECT_EQ(same.At(x).q, trajectory.At(x).q);
    EXPECT_EQ(same.At(x).rate, trajectory.At(x).rate);
    x.q = q0 + fit_.Offset(tau, 0.5, 0.3);  // the same motion from q0
    const KneeReference r = anchored.At(x);
    EXPECT_NEAR(r.tau, tau, 1e-7);
    EXPECT_NEAR(r.q, x.q[biped::kStanceKnee], 1e-6);
    EXPECT_NEAR(anchored.AtTau(tau).q, x.q[biped::kStanceKnee], 1e-12);
  }
  EXPECT_NEAR(anchored.AtTau(0.0).q, q0[biped::kStanceKnee], 1e-12);
  biped::Vec5 bad = q0;
  bad[0] = NAN;
  EXPECT_THROW((void)trajectory.AnchoredAt(bad), ContractViolation);
}

TEST_F(KneeTrackerTest, TorqueIsFeedforwardPlusPdAndSaturates) {
  const KneeTrajectory trajectory(fit_, 0.5, 0.5);
  const KneeTracker tracker(gait_, {1500, 60}, {});
  biped::BipedState x = fit_.StateAt(0.4, 0.5, 0.5);
  const KneeTorque on = tracker.Torque(trajectory, x);
  const double theta = std::clamp(biped::Phase(x.q), gait_.theta_plus, gait_.theta_minus);
  const double feedforward = gait_.FeedforwardAt(gait_.ReferenceAt(theta).s)[3];
  // On the reference: the feedforward (up to the reference's own 1e-6 agreement with the fit).
  EXPECT_NEAR(on.torque, feedforward, 1500 * 1e-6 + 60 * 1e-5);
  // 10 mrad and 0.1 rad/s off it: −G1·δq − G2·δq̇ more. The knee enters θ (DESIGN.md §2), so
  // the reference and the feedforward are those at the offset state's θ.
  biped::BipedState off = x;
  off.q[biped::kStanceKnee] += 0.01;
  off.qd[biped::kStanceKnee] += 0.1;
  const KneeTorque pd = tracker.Torque(trajectory, off);
  const double theta_off = std::clamp(biped::Phase(off.q), gait_.theta_plus, gait_.theta_minus);
  const double feedforward_off = gait_.FeedforwardAt(gait_.ReferenceAt(theta_off).s)[3];
  EXPECT_NEAR(pd.reference.q, trajectory.At(off).q, 0.0);
  const double expected = feedforward_off - 1500 * (off.q[biped::kStanceKnee] - pd.reference.q) -
                          60 * (off.qd[biped::kStanceKnee] - pd.reference.rate);
  EXPECT_NEAR(pd.torque, expected, 1e-9);
  EXPECT_FALSE(pd.saturated);
  off.q[biped::kStanceKnee] += 1.0;  // 1500 N·m asked: clamped at the actuator
  const KneeTorque big = tracker.Torque(trajectory, off);
  EXPECT_TRUE(big.saturated);
  EXPECT_DOUBLE_EQ(big.torque, -100.0);
}

TEST_F(KneeTrackerTest, EnvelopeAdmitsTheLibraryAndRefusesTighterLimitsNamingThem) {
  const KneeTracker tracker(gait_, {}, {});
  double q_max = -1e9, rate_max = 0.0;
  for (int i = 0; i <= 10; ++i) {
    const KneeTrajectory trajectory(fit_, 0.5, i / 10.0);
    const Result<void> ok = tracker.Admit(trajectory);
    EXPECT_TRUE(ok) << ok.error().message;
    for (int j = 0; j <= 100; ++j) {
      q_max = std::max(q_max, trajectory.AtTau(j / 100.0).q);
      rate_max = std::max(rate_max, std::abs(trajectory.AtTau(j / 100.0).rate));
    }
  }
  KneeEnvelope tight;
  tight.q_max = q_max - 0.01;
  const Result<void> angle = KneeTracker(gait_, {}, tight).Admit(KneeTrajectory(fit_, 0.5, 1.0));
  tight = {};
  tight.rate_max = 0.5 * rate_max;
  bool refused_rate = false;
  for (int i = 0; i <= 10; ++i) {
    const Result<void> r = KneeTracker(gait_, {}, tight).Admit(KneeTrajectory(fit_, 0.5, i / 10.0));
    if (!r) {
      refused_rate = true;
      EXPECT_NE(r.error().message.find("knee rate"), std::string::npos) << r.error().message;
    }
  }
  EXPECT_TRUE(refused_rate);
  if (angle) {
    // q_max was reached by another k_p; check the one that reached it is refused.
    bool refused = false;
    for (int i = 0; i <= 10; ++i) {
      tight = {};
      tight.q_max = q_max - 0.01;
      const Result<void> r =
          KneeTracker(gait_, {}, tight).Admit(KneeTrajectory(fit_, 0.5, i / 10.0));
      if (!r) {
        refused = true;
        EXPECT_NE(r.error().message.find("knee angle"), std::string::npos) << r.error().message;
      }
    }
    EXPECT_TRUE(refused);
  } else {
    EXPECT_NE(angle.error().message.find("knee angle"), std::string::npos) << angle.error().message;
  }
  KneeEnvelope bad;
  bad.q_min = 1.0;
  bad.q_max = 0.0;
  EXPECT_THROW(KneeTracker(gait_, {}, bad), ContractViolation);
  bad = {};
  bad.torque_max = 0.0;
  EXPECT_THROW(KneeTracker(gait_, {}, bad), ContractViolation);
}

// Each limit of the envelope on its own (issue 9): the trajectory that reaches the lowest angle,
// the highest angle or the fastest rate over k_p in [0, 1] is refused by a limit 0.01 inside that
// extreme, naming the limit, while the other k_p that stay inside it are still admitted.
TEST_F(KneeTrackerTest, EachEnvelopeLimitRefusesOnItsOwnNamingIt) {
  struct Extreme {
    double value;
    double k_p;
  };
  Extreme lowest{1e9, 0}, highest{-1e9, 0}, fastest{0, 0};
  for (int i = 0; i <= 10; ++i) {
    const KneeTrajectory trajectory(fit_, 0.5, i / 10.0);
    for (int j = 0; j <= 100; ++j) {
      const KneeReference r = trajectory.AtTau(j / 100.0);
      if (r.q < lowest.value) lowest = {r.q, i / 10.0};
      if (r.q > highest.value) highest = {r.q, i / 10.0};
      if (std::abs(r.rate) > fastest.value) fastest = {std::abs(r.rate), i / 10.0};
    }
  }
  struct Case {
    const char* limit;
    KneeEnvelope envelope;
    double k_p;
    const char* named;
  };
  KneeEnvelope q_min, q_max, rate_max;
  q_min.q_min = lowest.value + 0.01;
  q_max.q_max = highest.value - 0.01;
  rate_max.rate_max = fastest.value - 0.01;
  for (const Case& c : {Case{"q_min", q_min, lowest.k_p, "knee angle"},
                        Case{"q_max", q_max, highest.k_p, "knee angle"},
                        Case{"rate_max", rate_max, fastest.k_p, "knee rate"}}) {
    SCOPED_TRACE(c.limit);
    const KneeTracker tracker(gait_, {}, c.envelope);
    const Result<void> r = tracker.Admit(KneeTrajectory(fit_, 0.5, c.k_p));
    ASSERT_FALSE(r) << "a trajectory past " << c.limit << " must be refused";
    EXPECT_NE(r.error().message.find(c.named), std::string::npos) << r.error().message;
    EXPECT_TRUE(KneeTracker(gait_, {}, {}).Admit(KneeTrajectory(fit_, 0.5, c.k_p)))
        << "the default envelope admits it, so the refusal is this limit's";
  }
}

// The default envelope must admit every trajectory the planner can command (every step
// length, k_h_model and k_p in [0, 1]); a tighter one would turn feasible plans into
// fallbacks (measured with q_max = 0.2 rad: 5 of 92 plans refused at 0.201-0.204 rad).
TEST(KneeEnvelopeTest, DefaultEnvelopeAdmitsEveryPlannableTrajectory) {
  const std::filesystem::path dir = testing::SourceDir() / "tests" / "fixtures";
  Result<std::vector<stumble::StepLengthFit>> fits = stumble::LoadFits(dir / "fits_rabbit.json");
  Result<std::vector<gait::Gait>> gaits = gait::LoadGaitLibrary(dir / "gait_0439.json");
  ASSERT_TRUE(fits && gaits);
  const KneeTracker tracker((*gaits)[0], {}, {});  // Admit does not use the gait
  double q_max = -1e9, q_min = 1e9, rate_max = 0.0;
  for (const stumble::StepLengthFit& fit : *fits) {
    for (int h = 0; h <= 10; ++h) {
      for (int p = 0; p <= 10; ++p) {
        const KneeTrajectory trajectory(fit, h / 10.0, p / 10.0);
        const Result<void> ok = tracker.Admit(trajectory);
        EXPECT_TRUE(ok) << fit.step_length << " m: " << ok.error().message;
        for (int j = 0; j <= 100; ++j) {
          const KneeReference r = trajectory.AtTau(j / 100.0);
          q_max = std::max(q_max, r.q);
          q_min = std::min(q_min, r.q);
          rate_max = std::max(rate_max, std::abs(r.rate));
        }
      }
    }
  }
  testing::ReportMeasured("plannable_knee_angle_min_rad", q_min);
  testing::ReportMeasured("plannable_knee_angle_max_rad", q_max);
  testing::ReportMeasured("plannable_knee_rate_max_rad_s", rate_max);
}

// A 1 kHz sampled tracker behaves like the continuous law: the stumble step ends within a
// fraction of a millisecond and a few mrad of it, and the ticks are one per millisecond.
TEST_F(KneeTrackerTest, SampledTrackingMatchesContinuousTracking) {
  stumble::StumbleRunSettings run;
  run.steps_after = 1;
  KneeTrackingSettings sampled = KneeTrackingSettings::FromToeCatch(config_, 1e-3);
  KneeTrackingSettings continuous = KneeTrackingSettings::FromToeCatch(config_, 0.0);
  int ticks = 0;
  stumble::StumbleSpec counted = TrackedKneeStumble(fit_, gait_, 0.5, 0.5, 0.5, sampled);
  const auto torque = counted.knee_torque;
  counted.knee_torque = [&ticks, torque](double t, const biped::BipedState& x) {
    ++ticks;
    return torque(t, x);
  };
  const stumble::StumbleOutcome a = stumble::SimulateStumble(model_, gait_, config_, counted, run);
  const stumble::StumbleOutcome b = stumble::SimulateStumble(
      model_, gait_, config_, TrackedKneeStumble(fit_, gait_, 0.5, 0.5, 0.5, continuous), run);
  ASSERT_TRUE(a.completed_stumble_step) << a.failure;
  ASSERT_TRUE(b.completed_stumble_step) << b.failure;
  EXPECT_EQ(ticks, static_cast<int>(std::floor((a.times.strike - a.times.onset) / 1e-3)) + 1);
  const double dt = std::abs(a.times.strike - b.times.strike);
  const double dq = (a.pre_impact.q - b.pre_impact.q).cwiseAbs().maxCoeff();
  testing::ReportMeasured("sampled_1ms_vs_continuous_strike_time_difference_s", dt);
  testing::ReportMeasured("sampled_1ms_vs_continuous_pre_impact_q_max_abs_rad", dq);
  EXPECT_LT(dt, 5e-4);
  EXPECT_LT(dq, 5e-3);
  sampled.tick = -1e-3;
  EXPECT_THROW(TrackedKneeStumble(fit_, gait_, 0.5, 0.5, 0.5, sampled), ContractViolation);
}

}  // namespace
}  // namespace triprtd::tracking
