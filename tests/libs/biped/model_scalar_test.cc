// The scalar-generic model with automatic differentiation: values match the double model and
// derivatives match the analytic Jacobians and finite differences.
#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include <gtest/gtest.h>

#include "support/biped_fixtures.h"
#include "triprtd/biped/model.h"

namespace triprtd::biped {
namespace {

using Ad = Eigen::AutoDiffScalar<Eigen::Matrix<double, 10, 1>>;
using Vec5Ad = Eigen::Matrix<Ad, 5, 1>;

// Seeds (q, q̇) as the 10 independent variables.
void Seed(const Vec5& q, const Vec5& qd, Vec5Ad* q_ad, Vec5Ad* qd_ad) {
  for (int i = 0; i < 5; ++i) {
    (*q_ad)[i] = Ad(q[i], 10, i);
    (*qd_ad)[i] = Ad(qd[i], 10, 5 + i);
  }
}

TEST(ModelScalarTest, PositionAndVelocityDerivativesAreTheJacobian) {
  const BipedModel model = testing::LightProsthesisModel();
  Rng rng = MakeRng(41);
  for (int i = 0; i < 100; ++i) {
    const Vec5 q = testing::RandomConfiguration(&rng);
    const Vec5 qd = testing::RandomVelocity(&rng);
    const bool pis = i % 2 == 0;
    Vec5Ad q_ad, qd_ad;
    Seed(q, qd, &q_ad, &qd_ad);
    for (int p = 0; p < kNumPoints; ++p) {
      const Point point = static_cast<Point>(p);
      const Mat2x5 j = model.Jacobian(point, q, pis);
      const Eigen::Matrix<Ad, 2, 1> x = model.PositionT<Ad>(point, q_ad, pis);
      const Eigen::Matrix<Ad, 2, 1> v = model.VelocityT<Ad>(point, q_ad, qd_ad, pis);
      for (int r = 0; r < 2; ++r) {
        ASSERT_NEAR(x[r].value(), model.Position(point, q, pis)[r], 1e-14);
        ASSERT_LE((x[r].derivatives().head<5>() - j.row(r).transpose()).norm(), 1e-13);
        ASSERT_NEAR(v[r].value(), (j * qd)[r], 1e-13);
        // ∂v/∂q̇ = J, and ∂v/∂q · q̇ = J̇ q̇.
        ASSERT_LE((v[r].derivatives().tail<5>() - j.row(r).transpose()).norm(), 1e-13);
        ASSERT_NEAR(v[r].derivatives().head<5>().dot(qd),
                    model.JacobianDotTimesVelocity(point, q, qd, pis)[r], 1e-12);
      }
    }
  }
}

TEST(ModelScalarTest, DynamicsDerivativesMatchFiniteDifferences) {
  const BipedModel model = testing::LightProsthesisModel();
  Rng rng = MakeRng(42);
  const double h = 1e-6;
  for (int i = 0; i < 50; ++i) {
    const Vec5 q = testing::RandomConfiguration(&rng);
    const Vec5 qd = testing::RandomVelocity(&rng);
    const bool pis = i % 2 == 1;
    Vec5Ad q_ad, qd_ad;
    Seed(q, qd, &q_ad, &qd_ad);
    const DynamicsTermsT<Ad> d = model.DynamicsT<Ad>(q_ad, qd_ad, pis);
    const DynamicsTerms ref = model.Dynamics(q, qd, pis);
    for (int r = 0; r < 5; ++r) {
      ASSERT_NEAR(d.coriolis[r].value(), ref.coriolis[r], 1e-12);
      ASSERT_NEAR(d.gravity[r].value(), ref.gravity[r], 1e-12);
      for (int c = 0; c < 5; ++c)
        ASSERT_NEAR(d.mass_matrix(r, c).value(), ref.mass_matrix(r, c), 1e-12);
    }
    for (int k = 0; k < 10; ++k) {
      Vec5 dq = Vec5::Zero(), dqd = Vec5::Zero();
      (k < 5 ? dq : dqd)[k % 5] = h;
      const DynamicsTerms plus = model.Dynamics(q + dq, qd + dqd, pis);
      const DynamicsTerms minus = model.Dynamics(q - dq, qd - dqd, pis);
      for (int r = 0; r < 5; ++r) {
        const double fd_c = (plus.coriolis[r] - minus.coriolis[r]) / (2 * h);
        const double fd_g = (plus.gravity[r] - minus.gravity[r]) / (2 * h);
        ASSERT_NEAR(d.coriolis[r].derivatives()[k], fd_c, 1e-6 * (1 + std::abs(fd_c)));
        ASSERT_NEAR(d.gravity[r].derivatives()[k], fd_g, 1e-6 * (1 + std::abs(fd_g)));
        for (int c = 0; c < 5; ++c) {
          const double fd_m = (plus.mass_matrix(r, c) - minus.mass_matrix(r, c)) / (2 * h);
          ASSERT_NEAR(d.mass_matrix(r, c).derivatives()[k], fd_m, 1e-6 * (1 + std::abs(fd_m)));
        }
      }
    }
  }
}

}  // namespace
}  // namespace triprtd::biped
