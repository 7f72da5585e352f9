// Predictors: the oracle returns the trial's subinterval; the noisy predictor's measured miss
// rate over 10 000 draws lies within 3 σ of the configured one, its intervals have the
// configured width and lie in [0, 1], hits contain k_h and misses keep clear of it, and its
// draws depend only on (seed, request id, truth).
#include "triprtd/online/predictor.h"

#include <cmath>
#include <limits>
#include <sstream>

#include <gtest/gtest.h>

#include "support/biped_fixtures.h"
#include "triprtd/common/check.h"
#include "triprtd/common/rng.h"

namespace triprtd::online {
namespace {

TEST(OnlinePredictorTest, OracleReturnsTheTrialsSubinterval) {
  const OraclePredictor oracle;
  for (int i = 0; i < 10; ++i) {
    const reach::Subinterval k = reach::UniformSubinterval(i, 10);
    for (double k_h : {k.lo, k.mid(), k.hi}) {
      Result<HumanPredictionData> p = oracle.Predict(40 + i, 3, {k_h, k});
      ASSERT_TRUE(p) << p.error().message;
      EXPECT_EQ(p->kh_lo, k.lo);
      EXPECT_EQ(p->kh_hi, k.hi);
      EXPECT_EQ(p->request_id, static_cast<std::uint64_t>(40 + i));
      EXPECT_EQ(p->trial_id, 3u);
      EXPECT_EQ(p->predictor, "oracle");
      EXPECT_TRUE(p->Contains(k_h));
    }
  }
}

TEST(OnlinePredictorTest, OracleRefusesAnInconsistentTruth) {
  const OraclePredictor oracle;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(oracle.Predict(1, 1, {0.75, {0.1, 0.2}}));  // k_h outside its subinterval
  EXPECT_FALSE(oracle.Predict(1, 1, {nan, {0.1, 0.2}}));
  EXPECT_FALSE(oracle.Predict(1, 1, {0.15, {0.2, 0.1}}));  // inverted
  EXPECT_FALSE(oracle.Predict(1, 1, {1.05, {1.0, 1.1}}));  // beyond [0, 1]
  Result<HumanPredictionData> bad = oracle.Predict(1, 1, {nan, {0.1, 0.2}});
  EXPECT_NE(bad.error().message.find("truth.k_h"), std::string::npos);
}

TEST(OnlinePredictorTest, NoisyMissRateWidthAndRangeAreAsConfigured) {
  for (const auto& [width, miss_rate] :
       {std::pair{0.1, 0.05}, std::pair{0.2, 0.3}, std::pair{0.45, 0.5}, std::pair{0.1, 0.0},
        std::pair{0.05, 1.0}, std::pair{1.0, 0.0}}) {
    const NoisyPredictor noisy(width, miss_rate, 77);
    Rng truth_rng = MakeRng(5);
    const int n = 10000;
    int misses = 0;
    double worst_width = 0.0, worst_miss_gap = 1.0;
    for (int k = 0; k < n; ++k) {
      // Truths everywhere, ends included.
      const double k_h = k % 100 == 0   ? 0.0
                         : k % 100 == 1 ? 1.0
                                        : UniformScalar(&truth_rng, 0.0, 1.0);
      Result<HumanPredictionData> p =
          noisy.Predict(static_cast<std::uint64_t>(k + 1), 9, {k_h, {}});
      ASSERT_TRUE(p) << p.error().message;
      ASSERT_GE(p->kh_lo, 0.0);
      ASSERT_LE(p->kh_hi, 1.0);
      ASSERT_LE(p->kh_lo, p->kh_hi);
      EXPECT_EQ(p->predictor, "noisy");
      worst_width = std::max(worst_width, std::abs((p->kh_hi - p->kh_lo) - width));
      if (!p->Contains(k_h)) {
        ++misses;
        worst_miss_gap = std::min(worst_miss_gap, std::max(p->kh_lo - k_h, k_h - p->kh_hi));
      }
    }
    const double rate = static_cast<double>(misses) / n;
    const double sigma = std::sqrt(miss_rate * (1.0 - miss_rate) / n);
    std::ostringstream name;
    name << "miss rate at width " << width << ", configured " << miss_rate;
    testing::ReportMeasured(name.str(), rate);
    EXPECT_LE(std::abs(rate - miss_rate), 3.0 * sigma + 1e-12)
        << "width " << width << " miss_rate " << miss_rate;
    EXPECT_LE(worst_width, 1e-12);
    if (misses > 0) {
      EXPECT_GE(worst_miss_gap, NoisyPredictor::kMissGap * (1 - 1e-6));
    }
  }
}

TEST(OnlinePredictorTest, NoisyHitsAreCentredUniformlyAroundTheTruth) {
  // Away from the ends the centre is k_h + U[−w/2, w/2]: mean offset 0, variance w²/12.
  const double w = 0.2;
  const NoisyPredictor noisy(w, 0.0, 3);
  const int n = 10000;
  double sum = 0.0, sum_sq = 0.0;
  for (int k = 0; k < n; ++k) {
    const HumanPredictionData p = *noisy.Predict(static_cast<std::uint64_t>(k), 0, {0.5, {}});
    const double offset = 0.5 * (p.kh_lo + p.kh_hi) - 0.5;
    sum += offset;
    sum_sq += offset * offset;
  }
  const double mean = sum / n, variance = sum_sq / n - mean * mean;
  EXPECT_LE(std::abs(mean), 3.0 * std::sqrt(w * w / 12.0 / n));
  EXPECT_NEAR(variance, w * w / 12.0, 0.05 * w * w / 12.0);
}

TEST(OnlinePredictorTest, NoisyIsDeterministicPerSeedAndRequest) {
  const NoisyPredictor a(0.1, 0.2, 11), b(0.1, 0.2, 11), c(0.1, 0.2, 12);
  int differ = 0;
  for (std::uint64_t id = 1; id <= 100; ++id) {
    const HumanPredictionData pa = *a.Predict(id, 0, {0.3, {}});
    const HumanPredictionData pb = *b.Predict(id, 0, {0.3, {}});
    EXPECT_EQ(pa.kh_lo, pb.kh_lo);
    EXPECT_EQ(pa.kh_hi, pb.kh_hi);
    differ += c.Predict(id, 0, {0.3, {}})->kh_lo != pa.kh_lo;
  }
  // Order does not matter: asking for request 50 alone gives what the sweep gave.
  EXPECT_EQ(a.Predict(50, 0, {0.3, {}})->kh_lo, b.Predict(50, 0, {0.3, {}})->kh_lo);
  EXPECT_GT(differ, 90);
}

TEST(OnlinePredictorTest, BadParametersThrowBadTruthFails) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(NoisyPredictor(0.0, 0.1, 1), ContractViolation);
  EXPECT_THROW(NoisyPredictor(-0.1, 0.1, 1), ContractViolation);
  EXPECT_THROW(NoisyPredictor(1.5, 0.0, 1), ContractViolation);
  EXPECT_THROW(NoisyPredictor(nan, 0.0, 1), ContractViolation);
  EXPECT_THROW(NoisyPredictor(0.1, -0.01, 1), ContractViolation);
  EXPECT_THROW(NoisyPredictor(0.1, 1.01, 1), ContractViolation);
  EXPECT_THROW(NoisyPredictor(0.1, nan, 1), ContractViolation);
  EXPECT_THROW(NoisyPredictor(0.6, 0.1, 1), ContractViolation);  // no room for a miss
  EXPECT_NO_THROW(NoisyPredictor(1.0, 0.0, 1));
  EXPECT_NO_THROW(NoisyPredictor(0.5 - NoisyPredictor::kMissGap, 1.0, 1));
  const NoisyPredictor noisy(0.1, 0.1, 1);
  EXPECT_FALSE(noisy.Predict(1, 1, {nan, {}}));
  EXPECT_FALSE(noisy.Predict(1, 1, {1.2, {}}));
  EXPECT_FALSE(noisy.Predict(1, 1, {-0.2, {}}));
}

}  // namespace
}  // namespace triprtd::online
