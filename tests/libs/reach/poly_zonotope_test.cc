// Every polynomial-zonotope operation against brute-force sampling: draw factor values, map the
// sampled points through the exact operation, and check the result set contains them — with
// the dependent factors at the same values (the strict test: only independent generators are
// free). Exact operations are also checked for equality.
#include "triprtd/reach/poly_zonotope.h"

#include <map>

#include <gtest/gtest.h>

#include "support/biped_fixtures.h"
#include "triprtd/common/check.h"
#include "triprtd/common/rng.h"

namespace triprtd::reach {
namespace {

constexpr int kSamples = 2000;
using Factors = std::map<FactorId, double>;

PolyZonotope RandomPz(Rng* rng, int n, const std::vector<FactorId>& ids, int h, int q) {
  PolyZonotope z = PolyZonotope::Point(
      UniformVector<2>(rng, Eigen::Vector2d::Constant(-1), Eigen::Vector2d::Constant(1)).head(n));
  z.ids.assign(ids.begin(), ids.end());
  z.g.resize(n, h);
  z.e.resize(static_cast<int>(ids.size()), h);
  for (int i = 0; i < h; ++i) {
    for (int r = 0; r < n; ++r) z.g(r, i) = UniformScalar(rng, -1.0, 1.0);
    for (size_t k = 0; k < ids.size(); ++k)
      z.e(static_cast<int>(k), i) = static_cast<int>(UniformScalar(rng, 0.0, 3.999));
  }
  z.gi.resize(n, q);
  for (int j = 0; j < q; ++j) {
    for (int r = 0; r < n; ++r) z.gi(r, j) = UniformScalar(rng, -0.2, 0.2);
  }
  return Compact(z);
}

Factors RandomFactors(Rng* rng, const std::vector<FactorId>& ids) {
  Factors f;
  for (FactorId id : ids) f[id] = UniformScalar(rng, -1.0, 1.0);
  return f;
}

Eigen::VectorXd Dependent(const PolyZonotope& z, const Factors& f) {
  Eigen::VectorXd values(z.ids.size());
  for (size_t k = 0; k < z.ids.size(); ++k) values[k] = f.at(z.ids[k]);
  return z.Evaluate(values);
}

// A sample of z at factors f and random independent values.
Eigen::VectorXd Sample(Rng* rng, const PolyZonotope& z, const Factors& f) {
  Eigen::VectorXd beta(z.independent());
  for (int j = 0; j < beta.size(); ++j) beta[j] = UniformScalar(rng, -1.0, 1.0);
  return Dependent(z, f) + z.gi * beta;
}

// x ∈ z with z's dependent factors at f (2-D sets, or 1-D through the interval).
bool InSet(const PolyZonotope& z, const Factors& f, const Eigen::VectorXd& x, double tol = 1e-10) {
  const Eigen::VectorXd d = x - Dependent(z, f);
  if (z.dim() == 1) return std::abs(d[0]) <= z.gi.cwiseAbs().sum() + tol;
  return Contains2d(Zonotope{Eigen::Vector2d::Zero(), z.gi}, d.head<2>(), tol);
}

const std::vector<FactorId> kIds = {1, 2, 3};

TEST(PolyZonotope, ExactPlusKeepsSharedFactorsEqual) {
  Rng rng = MakeRng(1);
  for (int t = 0; t < 50; ++t) {
    const PolyZonotope a = RandomPz(&rng, 2, {1, 2}, 4, 0), b = RandomPz(&rng, 2, {2, 3}, 4, 0);
    const PolyZonotope s = ExactPlus(a, b);
    for (int k = 0; k < 40; ++k) {
      const Factors f = RandomFactors(&rng, kIds);
      EXPECT_LT((Dependent(s, f) - Dependent(a, f) - Dependent(b, f)).norm(), 1e-12);
    }
  }
}

TEST(PolyZonotope, MinkowskiSumTreatsOperandsAsIndependent) {
  Rng rng = MakeRng(2);
  const PolyZonotope a = RandomPz(&rng, 2, {1, 2}, 4, 2), b = RandomPz(&rng, 2, {1, 2}, 4, 2);
  const PolyZonotope s = MinkowskiSum(a, b);
  ASSERT_EQ(s.ids.size(), 4u);  // b's factors renamed
  for (int k = 0; k < kSamples; ++k) {
    const Factors fa = RandomFactors(&rng, {1, 2}), fb = RandomFactors(&rng, {1, 2});
    const Eigen::VectorXd x = Sample(&rng, a, fa) + Sample(&rng, b, fb);
    Factors f = fa;
    f[s.ids[2]] = fb.at(1);
    f[s.ids[3]] = fb.at(2);
    EXPECT_TRUE(InSet(s, f, x));
  }
}

TEST(PolyZonotope, LinearAndIntervalMapsContainTheImages) {
  Rng rng = MakeRng(3);
  const PolyZonotope z = RandomPz(&rng, 2, kIds, 6, 2);
  const Eigen::Matrix2d m = Eigen::Matrix2d::Random();
  const Eigen::Matrix2d lo = m.array() - 0.05, hi = m.array() + 0.05;
  const PolyZonotope mz = LinearMap(m, z), iz = IntervalMap(lo, hi, z);
  for (int k = 0; k < kSamples; ++k) {
    const Factors f = RandomFactors(&rng, kIds);
    const Eigen::VectorXd x = Sample(&rng, z, f);
    EXPECT_TRUE(InSet(mz, f, m * x));
    Eigen::Matrix2d ms;
    for (int r = 0; r < 4; ++r) ms(r) = UniformScalar(&rng, lo(r), hi(r));
    EXPECT_TRUE(InSet(iz, f, ms * x));
  }
  EXPECT_THROW(IntervalMap(hi, lo, z), ContractViolation);
}

TEST(PolyZonotope, ProductsContainTheProductsOfSamples) {
  Rng rng = MakeRng(4);
  for (int t = 0; t < 10; ++t) {
    const PolyZonotope u = RandomPz(&rng, 2, {1, 2}, 3, 2), x = RandomPz(&rng, 2, {2, 3}, 3, 2);
    const PolyZonotope s = RandomPz(&rng, 1, {1, 3}, 3, 1);
    const PolyZonotope ux = Multiply(RotationOf(u), x), sx = ScalarTimes(s, x);
    for (int k = 0; k < kSamples / 10; ++k) {
      const Factors f = RandomFactors(&rng, kIds);
      const Eigen::VectorXd uv = Sample(&rng, u, f), xv = Sample(&rng, x, f),
                            sv = Sample(&rng, s, f);
      Eigen::Matrix2d r;
      r << uv[0], -uv[1], uv[1], uv[0];
      EXPECT_TRUE(InSet(ux, f, r * xv));
      EXPECT_TRUE(InSet(sx, f, sv[0] * xv));
    }
    // Without independent generators the product is exact.
    const PolyZonotope u0 = RandomPz(&rng, 2, {1, 2}, 3, 0), x0 = RandomPz(&rng, 2, {2, 3}, 3, 0);
    const PolyZonotope p0 = Multiply(RotationOf(u0), x0);
    EXPECT_EQ(p0.independent(), 0);
    const Factors f = RandomFactors(&rng, kIds);
    const Eigen::VectorXd uv = Dependent(u0, f);
    Eigen::Matrix2d r;
    r << uv[0], -uv[1], uv[1], uv[0];
    EXPECT_LT((Dependent(p0, f) - r * Dependent(x0, f)).norm(), 1e-12);
  }
}

TEST(PolyZonotope, ReductionKeepsDecisionMonomialsAndContainsTheSet) {
  Rng rng = MakeRng(5);
  const PolyZonotope z = RandomPz(&rng, 2, kIds, 30, 20);
  const PolyZonotope r = Reduce(z, {2}, 5, 4);
  EXPECT_LE(r.independent(), 4);
  // Monomials in factor 2 alone survive unchanged.
  const SplitResult before = SplitOnFactor(z, 2), after = SplitOnFactor(r, 2);
  EXPECT_EQ(before.poly.dependent(), after.poly.dependent());
  for (int k = 0; k < kSamples; ++k) {
    const Factors f = RandomFactors(&rng, kIds);
    EXPECT_TRUE(InSet(r, f, Sample(&rng, z, f)));
  }
  EXPECT_THROW(Reduce(z, {}, 5, 1), ContractViolation);
}

TEST(PolyZonotope, ZonotopeAndIntervalHullsContainTheSet) {
  Rng rng = MakeRng(6);
  const PolyZonotope z = RandomPz(&rng, 2, kIds, 8, 3);
  const Zonotope zz = ToZonotope(z);
  Eigen::VectorXd lo, hi;
  IntervalHull(z, &lo, &hi);
  for (int k = 0; k < kSamples; ++k) {
    const Eigen::VectorXd x = Sample(&rng, z, RandomFactors(&rng, kIds));
    EXPECT_TRUE(Contains2d(zz, x.head<2>(), 1e-10));
    EXPECT_TRUE((x.array() >= lo.array() - 1e-12).all() && (x.array() <= hi.array() + 1e-12).all());
  }
}

TEST(PolyZonotope, SlicesAreTheExactRestrictions) {
  Rng rng = MakeRng(7);
  const PolyZonotope z = RandomPz(&rng, 2, kIds, 8, 0);
  const PolyZonotope point = SliceAtPoint(z, 2, 0.3);
  const PolyZonotope interval = SliceOnInterval(z, 2, -0.2, 0.7);
  for (int k = 0; k < 200; ++k) {
    Factors f = RandomFactors(&rng, kIds);
    Factors fp = f;
    fp[2] = 0.3;
    EXPECT_LT((Dependent(point, f) - Dependent(z, fp)).norm(), 1e-12);
    // α2 ∈ [−0.2, 0.7] ↔ α' = (α2 − 0.25)/0.45 ∈ [−1, 1].
    const double a2 = UniformScalar(&rng, -0.2, 0.7);
    Factors fz = f, fi = f;
    fz[2] = a2;
    fi[2] = (a2 - 0.25) / 0.45;
    EXPECT_LT((Dependent(interval, fi) - Dependent(z, fz)).norm(), 1e-12);
  }
  EXPECT_THROW(SliceAtPoint(z, 2, 1.5), ContractViolation);
  EXPECT_THROW(SliceOnInterval(z, 2, 0.5, 0.2), ContractViolation);
}

TEST(PolyZonotope, SplitAndEvaluationInTheDecisionFactor) {
  Rng rng = MakeRng(8);
  const PolyZonotope z = RandomPz(&rng, 2, kIds, 10, 2);
  const SplitResult split = SplitOnFactor(z, 2);
  for (int k = 0; k < kSamples; ++k) {
    const Factors f = RandomFactors(&rng, kIds);
    const Eigen::VectorXd x = Sample(&rng, z, f);
    const Eigen::VectorXd poly = EvaluateIn(split.poly, 2, f.at(2));
    EXPECT_TRUE(Contains2d(Zonotope{poly + split.buffer.c, split.buffer.g}, x.head<2>(), 1e-10));
  }
  // The gradient against central differences.
  double worst = 0.0;
  for (double a : {-0.9, -0.3, 0.0, 0.4, 0.8}) {
    SetVector d;
    EvaluateIn(split.poly, 2, a, &d);
    const double h = 1e-6;
    const Eigen::VectorXd fd =
        (EvaluateIn(split.poly, 2, a + h) - EvaluateIn(split.poly, 2, a - h)) / (2 * h);
    worst = std::max(worst, (fd - d).norm());
  }
  testing::ReportMeasured("poly gradient vs central difference", worst);
  EXPECT_LT(worst, 1e-8);
  EXPECT_THROW(EvaluateIn(z, 2, 0.0), ContractViolation);  // depends on more than factor 2
}

TEST(PolyZonotope, ZonotopeVerticesBoundTheSamples) {
  Rng rng = MakeRng(10);
  const Zonotope z = ToZonotope(RandomPz(&rng, 2, kIds, 5, 3));
  const std::vector<Eigen::Vector2d> v = Vertices2d(z);
  // Convex, counter-clockwise polygon containing every sample, each vertex on the boundary.
  for (size_t i = 0; i < v.size(); ++i) {
    const Eigen::Vector2d e1 = v[(i + 1) % v.size()] - v[i],
                          e2 = v[(i + 2) % v.size()] - v[(i + 1) % v.size()];
    EXPECT_GE(e1.x() * e2.y() - e1.y() * e2.x(), -1e-12);
    EXPECT_TRUE(Contains2d(z, v[i], 1e-9));
  }
  for (int k = 0; k < 500; ++k) {
    Eigen::VectorXd beta(z.g.cols());
    for (int j = 0; j < beta.size(); ++j) beta[j] = UniformScalar(&rng, -1.0, 1.0);
    const Eigen::Vector2d x = z.c + z.g * beta;
    bool inside = true;
    for (size_t i = 0; i < v.size(); ++i) {
      const Eigen::Vector2d e = v[(i + 1) % v.size()] - v[i], d = x - v[i];
      inside &= e.x() * d.y() - e.y() * d.x() >= -1e-10;
    }
    EXPECT_TRUE(inside);
  }
}

TEST(PolyZonotope, ValidateNamesTheProblem) {
  PolyZonotope z = PolyZonotope::Linear(Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0), 1);
  z.Validate();
  z.ids = {2, 1};
  z.e = ExponentMatrix::Ones(2, 1);
  EXPECT_THROW(z.Validate(), ContractViolation);
  z = PolyZonotope::Linear(Eigen::Vector2d(0, NAN), Eigen::Vector2d(1, 0), 1);
  EXPECT_THROW(z.Validate(), ContractViolation);
}

// Bounded storage: a product of many terms in few monomials merges as it goes (so it fits even
// though its raw term count is far above the capacity, and stays the same set), and a result
// that cannot fit is a ContractViolation that names the capacity — never a silent overflow.
TEST(PolyZonotope, ProductsMergeAsTheyGoAndOverflowIsNamed) {
  Rng rng = MakeRng(19);
  const PolyZonotope a = RandomPz(&rng, 1, {1, 2}, 60, 0), b = RandomPz(&rng, 2, {1, 2}, 60, 0);
  const int ha = a.dependent(), hb = b.dependent();
  ASSERT_GT(ha + hb + ha * hb, kMaxDependent);  // the terms before merging
  const PolyZonotope p = ScalarTimes(a, b);
  EXPECT_LE(p.dependent(), 7 * 7 - 1);  // monomials α1^i α2^j, i, j ≤ 6
  for (int k = 0; k < 200; ++k) {
    const Factors f = RandomFactors(&rng, {1, 2});
    EXPECT_LT((Dependent(p, f) - Dependent(a, f)[0] * Dependent(b, f)).norm(), 1e-9);
  }
  const PolyZonotope wide = RandomPz(&rng, 2, {1}, 1, 120);
  try {
    (void)ExactPlus(wide, wide);
    ADD_FAILURE() << "240 independent generators fit a capacity of " << kMaxIndependent;
  } catch (const ContractViolation& error) {
    EXPECT_NE(std::string(error.what()).find("capacity 192"), std::string::npos) << error.what();
  }
  const PolyZonotope five = RandomPz(&rng, 2, {1, 2, 3, 4, 5}, 3, 0);
  const PolyZonotope other = RandomPz(&rng, 2, {6, 7, 8, 9, 10}, 3, 0);
  EXPECT_THROW((void)ExactPlus(five, other), ContractViolation);  // 10 factors, capacity 8
  EXPECT_THROW((void)LinearMap(Eigen::MatrixXd::Identity(5, 5),
                               PolyZonotope::Point(Eigen::VectorXd::Zero(2))),
               ContractViolation);
}

}  // namespace
}  // namespace triprtd::reach
