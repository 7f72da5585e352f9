#include "triprtd/stumble/trajectory_fit.h"

#include <gtest/gtest.h>

#include "triprtd/common/check.h"
#include "triprtd/common/rng.h"

namespace triprtd::stumble {
namespace {

JointVelocityFit KnownFit() {
  JointVelocityFit f;
  f.during << 0.3, -0.8, 1.5, -2.0, 0.7, 0.4;
  f.after << -0.2, 0.5, 0.9, -1.1, 0.3, -0.6;
  return f;
}

TEST(TrajectoryFitTest, RecoversExactCoefficientsFromNoiselessSamples) {
  const JointVelocityFit truth = KnownFit();
  std::vector<VelocitySample> samples;
  for (double k : {0.0, 0.33, 0.66, 1.0}) {
    for (int i = 0; i <= 40; ++i) {
      const double tau = i / 40.0;
      samples.push_back({tau, k, truth.Velocity(tau, k)});
    }
  }
  Result<JointVelocityFit> fit = FitJointVelocity(samples);
  ASSERT_TRUE(fit.has_value()) << fit.error().message;
  EXPECT_LE((fit->during - truth.during).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LE((fit->after - truth.after).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(TrajectoryFitTest, PositionIsTheIntegralOfVelocityAndAffineInK) {
  const JointVelocityFit f = KnownFit();
  for (double k : {0.0, 0.4, 1.0}) {
    EXPECT_DOUBLE_EQ(f.Position(0.0, k), 0.0);
    // Midpoint-rule integration with a fine step as the oracle (midpoints never sit on the
    // velocity jump at τ = 0.5).
    double integral = 0.0;
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
      const double b = static_cast<double>(i + 1) / n;
      integral += f.Velocity((i + 0.5) / n, k) / n;
      if (i % 5000 == 4999) {
        EXPECT_NEAR(f.Position(b, k), integral, 1e-8) << "tau " << b;
      }
    }
  }
  for (double tau : {0.1, 0.5, 0.8, 1.0}) {
    const auto pq = f.PositionAffine(tau);
    EXPECT_NEAR(f.Position(tau, 0.7), pq[0] + 0.7 * pq[1], 1e-15);
  }
}

TEST(TrajectoryFitTest, BadInputIsRejected) {
  const JointVelocityFit f = KnownFit();
  EXPECT_THROW(f.Velocity(0.5, 1.6), ContractViolation);  // extrapolation stops at [-0.5, 1.5]
  EXPECT_THROW(f.Position(-0.1, 0.5), ContractViolation);
  std::vector<VelocitySample> one_k;
  for (int i = 0; i <= 20; ++i) one_k.push_back({i / 20.0, 0.5, 1.0});
  Result<JointVelocityFit> fit = FitJointVelocity(one_k);
  ASSERT_FALSE(fit.has_value());
  EXPECT_NE(fit.error().message.find("two values of k"), std::string::npos);
  std::vector<VelocitySample> out_of_range = {{0.2, 1.5, 0.0}};
  EXPECT_FALSE(FitJointVelocity(out_of_range).has_value());
}

TEST(TrajectoryFitTest, WeightedEndSamplesAndDisplacementsAreMatched) {
  // Data no degree-4 polynomial fits: a velocity that jumps near τ = 1. Unweighted, the fit
  // misses the τ = 1 value; with the τ = 1 samples weighted it comes out there (within the
  // rounding left by the other samples), and a heavily weighted displacement row is matched.
  auto truth = [](double tau, double k) { return (tau > 0.9 ? 3.0 : 0.0) + 0.5 * k; };
  std::vector<VelocitySample> plain, weighted;
  std::vector<DisplacementSample> displacement;
  for (double k : {0.0, 1.0}) {
    double integral = 0.0;
    for (int i = 0; i <= 200; ++i) {
      const double tau = i / 200.0;
      plain.push_back({tau, k, truth(tau, k)});
      weighted.push_back({tau, k, truth(tau, k), i == 200 ? 1e6 : 1.0});
      if (i > 0) integral += 0.5 * (truth(tau, k) + truth((i - 1) / 200.0, k)) / 200.0;
    }
    displacement.push_back({k, integral, 1e6});
  }
  Result<JointVelocityFit> a = FitJointVelocity(plain);
  Result<JointVelocityFit> b = FitJointVelocity(weighted, displacement);
  ASSERT_TRUE(a && b);
  for (double k : {0.0, 1.0}) {
    EXPECT_GT(std::abs(a->Velocity(1.0, k) - truth(1.0, k)), 0.1);
    EXPECT_NEAR(b->Velocity(1.0, k), truth(1.0, k), 1e-3);
    EXPECT_NEAR(b->Position(1.0, k), displacement[static_cast<int>(k)].displacement, 1e-3);
  }
  std::vector<VelocitySample> zero_weight = plain;
  zero_weight[3].weight = 0.0;
  EXPECT_FALSE(FitJointVelocity(zero_weight).has_value());
}

TEST(TrajectoryFitTest, TimeNormalisationMapsThePiecesAndInverts) {
  const TimeNormalisation n{0.30, 0.42, 0.80};
  EXPECT_DOUBLE_EQ(n.Tau(0.30), 0.0);
  EXPECT_DOUBLE_EQ(n.Tau(0.42), 0.5);
  EXPECT_DOUBLE_EQ(n.Tau(0.80), 1.0);
  for (double tau : {0.1, 0.5, 0.7, 1.0}) EXPECT_NEAR(n.Tau(n.Time(tau)), tau, 1e-14);
  EXPECT_NEAR(n.TauRate(0.2), 0.5 / 0.12, 1e-12);
  EXPECT_NEAR(n.TauRate(0.9), 0.5 / 0.38, 1e-12);
  const TimeNormalisation bad{0.5, 0.4, 0.8};
  EXPECT_THROW(bad.Tau(0.45), ContractViolation);
}

}  // namespace
}  // namespace triprtd::stumble
