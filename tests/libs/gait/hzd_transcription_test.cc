// The HZD transcription: AutoDiff derivatives against finite differences of the double
// evaluation, and impact invariance of the constructed virtual constraints.
#include "hzd_transcription_internal.h"

#include <unsupported/Eigen/AutoDiff>

#include <gtest/gtest.h>

#include "support/gait_fixtures.h"
#include "triprtd/biped/phase.h"

namespace triprtd::gait {
namespace {

using internal::kNumDecision;
using Z = Eigen::Matrix<double, kNumDecision, 1>;
using Ad = Eigen::AutoDiffScalar<Z>;

TEST(HzdTranscriptionTest, AutoDiffJacobianMatchesFiniteDifferences) {
  const biped::BipedModel model(biped::RabbitParams());
  GaitDesign design;
  design.step_length = 0.44;
  design.grid_intervals = 12;
  const Z z = internal::PackDecision(testing::SeedGuess(model));
  Eigen::Matrix<Ad, kNumDecision, 1> z_ad;
  for (int i = 0; i < kNumDecision; ++i) z_ad[i] = Ad(z[i], kNumDecision, i);
  const internal::Transcription<Ad> ad = internal::Transcribe<Ad>(model, design, z_ad);
  const internal::Transcription<double> ref = internal::Transcribe<double>(model, design, z);
  ASSERT_EQ(ad.rows.size(), ref.rows.size());
  const double h = 1e-6;
  double worst = 0.0;
  for (int k = 0; k < kNumDecision; ++k) {
    Z dz = Z::Zero();
    dz[k] = h;
    const auto plus = internal::Transcribe<double>(model, design, Z(z + dz));
    const auto minus = internal::Transcribe<double>(model, design, Z(z - dz));
    const double fd_cost = (plus.cost - minus.cost) / (2 * h);
    worst = std::max(worst, std::abs(ad.cost.derivatives()[k] - fd_cost) / (1 + std::abs(fd_cost)));
    for (std::size_t r = 0; r < ref.rows.size(); ++r) {
      ASSERT_NEAR(ad.rows[r].value(), ref.rows[r], 1e-12);
      const double fd = (plus.rows[r] - minus.rows[r]) / (2 * h);
      worst = std::max(worst, std::abs(ad.rows[r].derivatives()[k] - fd) / (1 + std::abs(fd)));
    }
  }
  testing::ReportMeasured("transcription_ad_vs_fd_max_relative_difference", worst);
  EXPECT_LE(worst, 1e-5);
}

TEST(HzdTranscriptionTest, ConstraintsAreImpactInvariant) {
  // The post-impact state of the pre-impact point on the surface lies on the surface again:
  // q⁺ = Φ(θ⁺) and q̇⁺ = Φ'(θ⁺) θ̇⁺, for any decision vector (not only a solution).
  const biped::BipedModel model(biped::RabbitParams());
  GaitDesign design;
  design.step_length = 0.44;
  const internal::Transcription<double> t = internal::Transcribe<double>(
      model, design, internal::PackDecision(testing::SeedGuess(model)));
  const Gait gait = internal::GaitFromTranscription(design, t);
  const GaitReference pre = gait.ReferenceAt(gait.theta_minus);
  biped::BipedState x_minus;
  x_minus.q = pre.q;
  x_minus.qd = pre.dq_dtheta * std::sqrt(2 * gait.zeta_minus);
  const biped::ImpactResult impact = biped::ApplyImpact(model, x_minus);
  const biped::BipedState expected = gait.FixedPoint();
  EXPECT_NEAR(biped::Phase(impact.post.q), gait.theta_plus, 1e-12);
  EXPECT_LE((impact.post.q - expected.q).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LE((impact.post.qd - expected.qd).cwiseAbs().maxCoeff(), 1e-10);
}

}  // namespace
}  // namespace triprtd::gait
