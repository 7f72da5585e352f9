#include "triprtd/gait/bezier.h"

#include <gtest/gtest.h>

#include "triprtd/common/rng.h"

namespace triprtd::gait {
namespace {

using Coeffs = Eigen::Matrix<double, 2, 6>;

TEST(BezierTest, EndpointsAndEndSlopesAreTheControlPoints) {
  Coeffs a;
  a << 0.1, 0.4, -0.2, 0.3, 0.9, 1.0,  //
      -1.0, 0.0, 0.5, 0.5, 0.2, 0.3;
  const auto start = EvaluateBezier<double, 2, 6>(a, 0.0);
  const auto end = EvaluateBezier<double, 2, 6>(a, 1.0);
  EXPECT_LE((start.value - a.col(0)).norm(), 1e-15);
  EXPECT_LE((end.value - a.col(5)).norm(), 1e-15);
  EXPECT_LE((start.d_ds - 5.0 * (a.col(1) - a.col(0))).norm(), 1e-13);
  EXPECT_LE((end.d_ds - 5.0 * (a.col(5) - a.col(4))).norm(), 1e-13);
}

TEST(BezierTest, DerivativesMatchFiniteDifferences) {
  Rng rng = MakeRng(51);
  Coeffs a;
  for (int i = 0; i < a.size(); ++i) a.data()[i] = UniformScalar(&rng, -1, 1);
  const double h = 1e-5;
  for (double s : {0.05, 0.3, 0.5, 0.77, 0.95}) {
    const auto p = EvaluateBezier<double, 2, 6>(a, s);
    const auto plus = EvaluateBezier<double, 2, 6>(a, s + h);
    const auto minus = EvaluateBezier<double, 2, 6>(a, s - h);
    EXPECT_LE((p.d_ds - (plus.value - minus.value) / (2 * h)).norm(), 1e-8);
    EXPECT_LE((p.d2_ds2 - (plus.d_ds - minus.d_ds) / (2 * h)).norm(), 1e-7);
  }
}

TEST(BezierTest, FitReproducesABezierCurveExactly) {
  Coeffs a;
  a << 0.1, 0.4, -0.2, 0.3, 0.9, 1.0,  //
      -1.0, 0.0, 0.5, 0.5, 0.2, 0.3;
  Eigen::VectorXd s = Eigen::VectorXd::LinSpaced(40, 0.0, 1.0);
  Eigen::Matrix<double, 2, Eigen::Dynamic> y(2, 40);
  for (int i = 0; i < 40; ++i) y.col(i) = EvaluateBezier<double, 2, 6>(a, s[i]).value;
  const Coeffs fit = FitBezier<2, 6>(s, y);
  EXPECT_LE((fit - a).cwiseAbs().maxCoeff(), 1e-10);
}

}  // namespace
}  // namespace triprtd::gait
