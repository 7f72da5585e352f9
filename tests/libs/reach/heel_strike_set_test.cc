// The heel-strike reachable sets on the library's fits (tests/fixtures/fits_rabbit.json, the
// fits.json of the 10-step-length RABBIT bundle): sampled containment against the exact
// kinematic heel-strike point, tightness, the k_p gradient, and bad input.
#include "triprtd/reach/heel_strike_set.h"

#include <algorithm>
#include <filesystem>

#include <gtest/gtest.h>

#include "support/biped_fixtures.h"
#include "support/fit_fixtures.h"
#include "triprtd/common/check.h"
#include "triprtd/common/rng.h"
#include "triprtd/reach/reach_io.h"
#include "triprtd/stumble/stumble_io.h"
#include "triprtd/targetset/target_set.h"

namespace triprtd::reach {
namespace {

class HeelStrikeSetTest : public testing::RabbitFitsTest {};

// The exact heel-strike coordinates of the fitted trajectories from q0.
Eigen::Vector2d Exact(const biped::BipedModel& model, const stumble::StepLengthFit& fit,
                      const biped::Vec5& q0, double k_h, double k_p) {
  return targetset::TargetCoordinates(model, q0 + fit.Offset(1.0, k_h, k_p),
                                      fit.VelocityPerTau(1.0, k_h, k_p), true);
}

TEST_F(HeelStrikeSetTest, ContainsEverySampledHeelStrike) {
  ASSERT_EQ(fits_->size(), 10u);
  const HeelStrikeReach reach(model_, *fits_);
  Rng rng = MakeRng(2024);
  const double two_degrees = 2.0 * M_PI / 180.0;
  long samples = 0, outside_xr = 0, outside_split = 0;
  for (int s = 0; s < reach.step_lengths(); ++s) {
    for (int ih = 0; ih < 10; ++ih) {
      for (int ip = 0; ip < 10; ++ip) {
        const Subinterval kh = UniformSubinterval(ih, 10), kp = UniformSubinterval(ip, 10);
        for (int trial = 0; trial < 10; ++trial) {
          const biped::Vec5 q0 = reach.fit(s).onset_state.q +
                                 UniformVector<5>(&rng, biped::Vec5::Constant(-two_degrees),
                                                  biped::Vec5::Constant(two_degrees));
          Result<HeelStrikeSet> set = reach.Compose(s, q0, kh, kp);
          ASSERT_TRUE(set) << set.error().message;
          for (int m = 0; m < 11; ++m) {
            // The corners of the parameter box, then uniform samples.
            double k_h = UniformScalar(&rng, kh.lo, kh.hi), k_p = UniformScalar(&rng, kp.lo, kp.hi);
            if (m < 4) {
              k_h = (m & 1) ? kh.hi : kh.lo;
              k_p = (m & 2) ? kp.hi : kp.lo;
            }
            const ContainmentCheck c =
                CheckContainment(*set, k_h, k_p, Exact(model_, reach.fit(s), q0, k_h, k_p));
            outside_xr += !c.in_xr;
            outside_split += !c.in_split;
            ++samples;
          }
        }
      }
    }
  }
  testing::ReportMeasured("containment samples", samples);
  testing::ReportMeasured("outside X_R", outside_xr);
  testing::ReportMeasured("outside X_R,poly(k_p) + buffer", outside_split);
  EXPECT_GE(samples, 100000);
  EXPECT_EQ(outside_xr, 0);
  EXPECT_EQ(outside_split, 0);
}

TEST_F(HeelStrikeSetTest, ReportsTightnessPerStepLength) {
  const HeelStrikeReach reach(model_, *fits_);
  double overall_max = 0.0;
  for (int s = 0; s < reach.step_lengths(); ++s) {
    std::vector<double> ratios;
    for (int ih = 0; ih < 10; ++ih) {
      for (int ip = 0; ip < 10; ++ip) {
        const Subinterval kh = UniformSubinterval(ih, 10), kp = UniformSubinterval(ip, 10);
        const biped::Vec5 q0 = reach.fit(s).onset_state.q;
        const HeelStrikeSet set = *reach.Compose(s, q0, kh, kp);
        Eigen::VectorXd lo, hi;
        IntervalHull(set.xr, &lo, &hi);
        Eigen::Vector2d smin = Eigen::Vector2d::Constant(1e9), smax = -smin;
        for (int a = 0; a <= 8; ++a) {
          for (int b = 0; b <= 8; ++b) {
            const Eigen::Vector2d p =
                Exact(model_, reach.fit(s), q0, kh.lo + a * (kh.hi - kh.lo) / 8,
                      kp.lo + b * (kp.hi - kp.lo) / 8);
            smin = smin.cwiseMin(p);
            smax = smax.cwiseMax(p);
          }
        }
        for (int d = 0; d < 2; ++d) ratios.push_back((hi[d] - lo[d]) / (smax[d] - smin[d]));
      }
    }
    std::sort(ratios.begin(), ratios.end());
    testing::ReportMeasured(
        "step " + std::to_string(s) + " interval width / sampled extent, median",
        ratios[ratios.size() / 2]);
    testing::ReportMeasured("step " + std::to_string(s) + " interval width / sampled extent, max",
                            ratios.back());
    EXPECT_GE(ratios.front(), 1.0 - 1e-9);  // an enclosure is never narrower than the samples
    overall_max = std::max(overall_max, ratios.back());
  }
  testing::ReportMeasured("interval width / sampled extent, max over all", overall_max);
}

TEST_F(HeelStrikeSetTest, PolyGradientMatchesFiniteDifferences) {
  const HeelStrikeReach reach(model_, *fits_);
  double worst = 0.0;
  for (int s : {0, 5, 9}) {
    for (int ip : {0, 4, 9}) {
      const Subinterval kh = UniformSubinterval(3, 10), kp = UniformSubinterval(ip, 10);
      const HeelStrikeSet set = *reach.Compose(s, reach.fit(s).onset_state.q, kh, kp);
      for (double t : {0.1, 0.5, 0.9}) {
        const double k = kp.lo + t * (kp.hi - kp.lo), h = 1e-7;
        Eigen::Vector2d g;
        set.PolyAt(k, &g);
        const Eigen::Vector2d fd = (set.PolyAt(k + h) - set.PolyAt(k - h)) / (2 * h);
        worst = std::max(worst, (fd - g).norm() / std::max(1.0, g.norm()));
      }
    }
  }
  testing::ReportMeasured("X_R,poly gradient vs central difference (relative)", worst);
  EXPECT_LT(worst, 1e-6);
}

TEST_F(HeelStrikeSetTest, BadRequestsAreErrorsThatNameTheProblem) {
  const HeelStrikeReach reach(model_, *fits_);
  const biped::Vec5 q0 = reach.fit(0).onset_state.q;
  const Subinterval ok{0.1, 0.2};
  auto message = [](const Result<HeelStrikeSet>& r) {
    return r ? std::string() : r.error().message;
  };
  EXPECT_NE(message(reach.Compose(0, q0, {-0.1, 0.2}, ok)).find("K_h"), std::string::npos);
  EXPECT_NE(message(reach.Compose(0, q0, ok, {0.9, 1.2})).find("not inside [0, 1]"),
            std::string::npos);
  EXPECT_NE(message(reach.Compose(0, q0, {0.5, 0.4}, ok)).find("inverted"), std::string::npos);
  biped::Vec5 nan_q0 = q0;
  nan_q0[2] = NAN;
  EXPECT_NE(message(reach.Compose(0, nan_q0, ok, ok)).find("q_h3_swing_hip"), std::string::npos);
  EXPECT_NE(message(reach.Compose(10, q0, ok, ok)).find("unknown step-length index 10"),
            std::string::npos);
  EXPECT_NE(message(reach.Compose(-1, q0, ok, ok)).find("unknown step-length index"),
            std::string::npos);
  // A subinterval off the uniform grid is computed on the spot and still sound.
  Result<HeelStrikeSet> odd = reach.Compose(0, q0, {0.13, 0.37}, {0.52, 0.58});
  ASSERT_TRUE(odd) << odd.error().message;
  EXPECT_TRUE(CheckContainment(*odd, 0.2, 0.55, Exact(model_, reach.fit(0), q0, 0.2, 0.55)).in_xr);
}

TEST_F(HeelStrikeSetTest, TableRoundTripsThroughReachJsonAndDamageIsNamed) {
  const ReachTable table = BuildReachTable(*fits_, 10);
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / "triprtd_reach_test.json";
  ASSERT_TRUE(SaveReachTable(file, "hash", table));
  Result<ReachTable> loaded = LoadReachTable(file);
  ASSERT_TRUE(loaded) << loaded.error().message;
  ASSERT_EQ(loaded->sets.size(), table.sets.size());
  // The loaded table composes the same set as the one built in memory.
  const HeelStrikeReach built(model_, *fits_, table), read(model_, *fits_, *loaded);
  const biped::Vec5 q0 = fits_->at(4).onset_state.q;
  const HeelStrikeSet a =
      *built.Compose(4, q0, UniformSubinterval(2, 10), UniformSubinterval(7, 10));
  const HeelStrikeSet b =
      *read.Compose(4, q0, UniformSubinterval(2, 10), UniformSubinterval(7, 10));
  EXPECT_LT((a.xr.c - b.xr.c).norm(), 1e-15);
  EXPECT_LT((a.xr.g - b.xr.g).norm(), 1e-15);
  EXPECT_LT((a.xr.gi - b.xr.gi).norm(), 1e-15);
  std::filesystem::resize_file(file, std::filesystem::file_size(file) / 3);
  Result<ReachTable> truncated = LoadReachTable(file);
  ASSERT_FALSE(truncated);
  EXPECT_NE(truncated.error().message.find("triprtd_reach_test.json"), std::string::npos);
  std::filesystem::remove(file);
}

// The onset region: every angle within 2° of the fit's onset is accepted, the corners of the
// box included; a hair beyond on any one joint is refused, naming it and by how much.
TEST_F(HeelStrikeSetTest, CheckOnsetAcceptsTheTestedRegionAndRefusesOutsideNamingTheJoint) {
  const HeelStrikeReach reach(model_, *fits_);
  for (int s : {0, 9}) {
    const biped::Vec5 q0 = reach.fit(s).onset_state.q;
    EXPECT_TRUE(reach.CheckOnset(s, q0));
    EXPECT_TRUE(reach.CheckOnset(s, q0 + biped::Vec5::Constant(0.999 * kOnsetAngleTolerance)));
    EXPECT_TRUE(reach.CheckOnset(s, q0 - biped::Vec5::Constant(0.999 * kOnsetAngleTolerance)));
    for (int j = 0; j < biped::kNq; ++j) {
      biped::Vec5 off = q0;
      off[j] += (j % 2 ? -1.0 : 1.0) * 1.01 * kOnsetAngleTolerance;
      const Result<void> refused = reach.CheckOnset(s, off);
      ASSERT_FALSE(refused) << "joint " << j;
      EXPECT_NE(refused.error().message.find(biped::kCoordinateNames[j]), std::string::npos)
          << refused.error().message;
      EXPECT_NE(refused.error().message.find("2.02 deg"), std::string::npos)
          << refused.error().message;
    }
  }
  biped::Vec5 nan_q0 = reach.fit(0).onset_state.q;
  nan_q0[1] = NAN;
  EXPECT_FALSE(reach.CheckOnset(0, nan_q0));
  EXPECT_FALSE(reach.CheckOnset(10, reach.fit(0).onset_state.q));
}

// The sets live in bounded storage (poly_zonotope.h): at the largest supported settings every
// subproblem of the library composes; beyond them the settings are refused up front, not
// mid-composition.
TEST_F(HeelStrikeSetTest, ComposesAtTheLargestSupportedSettingsAndRefusesLarger) {
  const ComposeSettings largest{kMaxDependent, kMaxComposeIndependent};
  const HeelStrikeReach reach(model_, *fits_, 10, largest);
  int composed = 0;
  for (int s = 0; s < reach.step_lengths(); ++s) {
    for (int pair = 0; pair < 100; ++pair) {
      Result<HeelStrikeSet> set =
          reach.Compose(s, reach.fit(s).onset_state.q, UniformSubinterval(pair / 10, 10),
                        UniformSubinterval(pair % 10, 10));
      ASSERT_TRUE(set) << set.error().message;
      EXPECT_LE(set->xr.independent(), kMaxComposeIndependent);
      composed += 1;
    }
  }
  EXPECT_EQ(composed, 1000);
  for (const ComposeSettings bad :
       {ComposeSettings{kMaxDependent + 1, 8}, ComposeSettings{48, kMaxComposeIndependent + 1},
        ComposeSettings{48, 1}, ComposeSettings{-1, 8}}) {
    EXPECT_THROW({ const HeelStrikeReach refused(model_, *fits_, 10, bad); }, ContractViolation)
        << bad.max_dependent << " / " << bad.max_independent;
  }
}

}  // namespace
}  // namespace triprtd::reach
