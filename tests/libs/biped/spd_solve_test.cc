#include "spd_solve_internal.h"

#include <gtest/gtest.h>
#include <Eigen/Cholesky>

#include "triprtd/common/rng.h"

namespace triprtd::biped::internal {
namespace {

using Mat5 = Eigen::Matrix<double, 5, 5>;
using Vec5 = Eigen::Matrix<double, 5, 1>;

Mat5 RandomSpd(Rng* rng, double conditioning) {
  Mat5 a;
  for (int i = 0; i < 25; ++i) a.data()[i] = UniformScalar(rng, -1.0, 1.0);
  return a * a.transpose() + conditioning * Mat5::Identity();
}

TEST(SpdSolveTest, AgreesWithEigenLlt) {
  Rng rng = MakeRng(31);
  for (int i = 0; i < 1000; ++i) {
    const Mat5 h = RandomSpd(&rng, i % 2 == 0 ? 1e-3 : 1.0);
    Vec5 b;
    for (int k = 0; k < 5; ++k) b[k] = UniformScalar(&rng, -10.0, 10.0);
    Vec5 x;
    ASSERT_TRUE(SolveSpd<5>(h, b, &x));
    const Vec5 reference = h.llt().solve(b);
    ASSERT_LE((x - reference).norm(), 1e-9 * (1.0 + reference.norm()));
    ASSERT_LE((h * x - b).norm(), 1e-10 * (1.0 + b.norm()));
  }
}

TEST(SpdSolveTest, ReportsIndefiniteAndNonFiniteMatricesWithNaN) {
  Mat5 h = Mat5::Identity();
  h(2, 2) = -1.0;
  Vec5 x;
  EXPECT_FALSE(SolveSpd<5>(h, Vec5::Ones(), &x));
  EXPECT_TRUE(x.array().isNaN().all());
  h = Mat5::Identity();
  h(3, 3) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(SolveSpd<5>(h, Vec5::Ones(), &x));
  EXPECT_TRUE(x.array().isNaN().all());
}

}  // namespace
}  // namespace triprtd::biped::internal
