// The planner on the library's sets (fixtures: fits_rabbit.json, targetsets_rabbit.json):
// the Pontryagin difference by sampling, the exact feasible set against a dense grid, Ipopt
// against the exact set, the kinematic guarantee on sampled k_h, costs and bad input.
#include "triprtd/planner/planner.h"

#include <gtest/gtest.h>

#include "plan_nlp_internal.h"

#include "support/biped_fixtures.h"
#include "triprtd/common/check.h"
#include "triprtd/common/rng.h"
#include "triprtd/stumble/stumble_io.h"
#include "triprtd/targetset/target_set.h"
#include "triprtd/targetset/target_set_io.h"

namespace triprtd::planner {
namespace {

// Points of an n-interval grid over K̄p where the exact feasible set and the constraint's sign
// disagree (points within 1e-9 of an interval end skipped); *points counts the grid.
long GridMismatches(const Constraint& c, const FeasibleSet& intervals, int n, long* points) {
  long mismatches = 0;
  for (int g = 0; g <= n; ++g) {
    const double k = c.k_p().lo + g * (c.k_p().hi - c.k_p().lo) / n;
    bool inside = false, near_edge = false;
    for (const auto& [lo, hi] : intervals) {
      inside |= k > lo && k < hi;
      near_edge |= std::abs(k - lo) < 1e-9 || std::abs(k - hi) < 1e-9;
    }
    if (!near_edge && inside != (c.Margin(k) > 0.0)) ++mismatches;
    ++*points;
  }
  return mismatches;
}

class PlannerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::filesystem::path dir = testing::SourceDir() / "tests" / "fixtures";
    Result<std::vector<stumble::StepLengthFit>> fits = stumble::LoadFits(dir / "fits_rabbit.json");
    Result<std::vector<targetset::TargetSet>> sets =
        targetset::LoadTargetSets(dir / "targetsets_rabbit.json");
    ASSERT_TRUE(fits) << fits.error().message;
    ASSERT_TRUE(sets) << sets.error().message;
    fits_ = new std::vector<stumble::StepLengthFit>(*fits);
    targets_ = new std::vector<targetset::TargetSet>(*sets);
  }
  static void TearDownTestSuite() {
    delete fits_;
    delete targets_;
  }
  reach::HeelStrikeSet Set(int s, int ih, int ip) const {
    return *reach_.Compose(s, (*fits_)[s].onset_state.q, reach::UniformSubinterval(ih, 10),
                           reach::UniformSubinterval(ip, 10));
  }
  static std::vector<stumble::StepLengthFit>* fits_;
  static std::vector<targetset::TargetSet>* targets_;
  const biped::BipedModel model_{biped::RabbitParams()};
  const reach::HeelStrikeReach reach_{model_, *fits_};
};
std::vector<stumble::StepLengthFit>* PlannerTest::fits_ = nullptr;
std::vector<targetset::TargetSet>* PlannerTest::targets_ = nullptr;

TEST_F(PlannerTest, PontryaginDifferencePlusBufferStaysInTheTarget) {
  Rng rng = MakeRng(5);
  long checked = 0;
  double worst = -1.0;
  for (int s : {0, 4, 9}) {
    const reach::HeelStrikeSet set = Set(s, 5, 5);
    const ConstraintPolytope xc = PontryaginDifference((*targets_)[s].target, set.buffer);
    ASSERT_FALSE(xc.empty());
    for (int k = 0; k < 2000; ++k) {
      // A random point of X_C (convex combination of its vertices) plus one of the buffer.
      Eigen::VectorXd w(xc.vertices.size());
      for (int i = 0; i < w.size(); ++i) w[i] = UniformScalar(&rng, 0.0, 1.0);
      w /= w.sum();
      Eigen::Vector2d x = Eigen::Vector2d::Zero();
      for (int i = 0; i < w.size(); ++i) x += w[i] * xc.vertices[i];
      Eigen::VectorXd beta(set.buffer.g.cols());
      for (int j = 0; j < beta.size(); ++j)
        beta[j] = UniformScalar(&rng, -1.0, 1.0) > 0 ? 1.0 : -1.0;
      const Eigen::Vector2d b = set.buffer.c + set.buffer.g * beta;  // buffer vertices
      worst = std::max(worst, (*targets_)[s].target.SignedDistance(x + b));
      ++checked;
    }
  }
  testing::ReportMeasured("max signed distance of X_C ⊕ buffer samples to X_T [m]", worst);
  EXPECT_LE(worst, 1e-12);
  EXPECT_GT(checked, 0);
}

TEST_F(PlannerTest, ExactFeasibleSetMatchesADenseGridOnEverySubproblem) {
  long mismatches = 0, grid_points = 0;
  for (int s = 0; s < 10; ++s) {
    for (int ih = 0; ih < 10; ++ih) {
      for (int ip = 0; ip < 10; ++ip) {
        const reach::HeelStrikeSet set = Set(s, ih, ip);
        const ConstraintPolytope xc = PontryaginDifference((*targets_)[s].target, set.buffer);
        if (xc.empty()) continue;
        const Constraint c(set, xc);
        mismatches += GridMismatches(c, FeasibleIntervals(c), 400, &grid_points);
      }
    }
  }
  testing::ReportMeasured("grid points checked", grid_points);
  EXPECT_EQ(mismatches, 0);
}

TEST_F(PlannerTest, FeasiblePlansKeepEverySampledHeelStrikeInsideTheTarget) {
  Rng rng = MakeRng(9);
  const ExactSolver exact;
  int feasible = 0;
  long outside = 0, samples = 0;
  for (int s = 0; s < 10; ++s) {
    for (int ih = 0; ih < 10; ++ih) {
      for (int ip = 0; ip < 10; ++ip) {
        const reach::HeelStrikeSet set = Set(s, ih, ip);
        const PlanResult plan = PlanSubproblem(set, (*targets_)[s].target, Cost::Zero(), exact);
        if (!plan.feasible()) continue;
        ++feasible;
        EXPECT_GT(plan.margin, 0.0);
        for (int m = 0; m < 20; ++m) {
          const double k_h = m == 0   ? set.k_h.lo
                             : m == 1 ? set.k_h.hi
                                      : UniformScalar(&rng, set.k_h.lo, set.k_h.hi);
          const Eigen::Vector2d p = targetset::TargetCoordinates(
              model_, (*fits_)[s].onset_state.q + (*fits_)[s].Offset(1.0, k_h, plan.k_p),
              (*fits_)[s].VelocityPerTau(1.0, k_h, plan.k_p), true);
          outside += !(*targets_)[s].target.Contains(p);
          ++samples;
        }
      }
    }
  }
  testing::ReportMeasured("feasible subproblems (of 1000)", feasible);
  testing::ReportMeasured("sampled heel strikes of feasible plans", samples);
  EXPECT_GT(feasible, 0);
  EXPECT_EQ(outside, 0);
}

TEST_F(PlannerTest, IpoptAgreesWithTheExactSet) {
  const ExactSolver exact;
  const IpoptSolver ipopt;
  int both = 0, ipopt_only = 0, exact_only = 0, deadline = 0;
  for (int s : {0, 9}) {
    for (int ih : {0, 4, 9}) {
      for (int ip = 0; ip < 10; ++ip) {
        const reach::HeelStrikeSet set = Set(s, ih, ip);
        const PlanResult e = PlanSubproblem(set, (*targets_)[s].target, Cost::Zero(), exact);
        const PlanResult i = PlanSubproblem(set, (*targets_)[s].target, Cost::Zero(), ipopt);
        if (i.status == PlanStatus::kDeadline) {
          ++deadline;
          continue;
        }
        if (i.feasible()) {
          // Inside the exact set.
          bool inside = false;
          const Constraint c(set, PontryaginDifference((*targets_)[s].target, set.buffer));
          for (const auto& [lo, hi] : FeasibleIntervals(c)) inside |= i.k_p >= lo && i.k_p <= hi;
          EXPECT_TRUE(inside) << "s" << s << " ih" << ih << " ip" << ip << " k_p " << i.k_p;
        }
        both += e.feasible() && i.feasible();
        ipopt_only += !e.feasible() && i.feasible();
        exact_only += e.feasible() && !i.feasible();
      }
    }
  }
  testing::ReportMeasured("both feasible", both);
  testing::ReportMeasured("Ipopt deadline expired", deadline);
  EXPECT_EQ(ipopt_only, 0);
  EXPECT_EQ(exact_only, 0);  // Ipopt reports infeasible only where the exact set is empty
  EXPECT_GT(both, 0);
}

TEST_F(PlannerTest, CostsChooseWhatTheySay) {
  const ExactSolver exact;
  // The first subproblem with a feasible set is checked; finding none checks nothing.
  const auto check_first_feasible = [&]() -> bool {
    for (int s : {2, 7}) {
      for (int ih = 1; ih < 9; ++ih) {
        for (int ip = 0; ip < 10; ++ip) {
          const reach::HeelStrikeSet set = Set(s, ih, ip);
          const Constraint c(set, PontryaginDifference((*targets_)[s].target, set.buffer));
          const auto intervals = FeasibleIntervals(c);
          if (intervals.empty()) continue;
          // Preferred: no feasible grid point is closer to the preferred k_p than the answer.
          const double preferred = set.k_p.hi;  // at the edge, so the constraint decides
          const PlanResult p = exact.Solve(c, Cost::Preferred(preferred));
          EXPECT_TRUE(p.feasible());
          if (!p.feasible()) return true;
          for (int g = 0; g <= 200; ++g) {
            const double k = set.k_p.lo + g * (set.k_p.hi - set.k_p.lo) / 200;
            if (c.Margin(k) > 0.0) {
              EXPECT_GE(std::abs(k - preferred), std::abs(p.k_p - preferred) - 1e-8);
            }
          }
          return true;
        }
      }
    }
    return false;
  };
  EXPECT_TRUE(check_first_feasible()) << "no subproblem of steps 2 and 7 has a feasible set";
}

// What Ipopt consumes (libs/planner/src/plan_nlp_internal.h): the objective's gradient, the
// constraints' Jacobian and the Lagrangian's Hessian against central finite differences of the
// TNLP's own eval_f / eval_g / eval_jac_g, at interior points of every K̄p of two step lengths.
TEST_F(PlannerTest, IpoptsDerivativesMatchFiniteDifferences) {
  using internal::Index;
  using internal::Number;
  int points = 0;
  double worst_gradient = 0.0, worst_jacobian = 0.0, worst_hessian = 0.0;
  Rng rng = MakeRng(20261221, 3);
  for (int s : {2, 7}) {
    for (int ip = 0; ip < 10; ++ip) {
      const reach::HeelStrikeSet set = Set(s, 5, ip);
      const Constraint c(set, PontryaginDifference((*targets_)[s].target, set.buffer));
      const Cost cost = Cost::KneeWork((*fits_)[s].joints[biped::kStanceKnee]);
      internal::PlanNlp nlp(c, cost, set.k_p.lo, 1e-4);
      const Index m = c.rows();
      std::vector<Number> lambda(m);
      for (Number& l : lambda) l = UniformScalar(&rng, 0.0, 2.0);
      const double width = set.k_p.hi - set.k_p.lo;
      const double h = 1e-5 * width;
      const auto f = [&](double k) {
        Number v = 0;
        EXPECT_TRUE(nlp.eval_f(1, &k, true, v));
        return v;
      };
      const auto g = [&](double k) {
        std::vector<Number> v(m);
        EXPECT_TRUE(nlp.eval_g(1, &k, true, m, v.data()));
        return v;
      };
      const auto jac = [&](double k) {
        std::vector<Number> v(m);
        EXPECT_TRUE(nlp.eval_jac_g(1, &k, true, m, m, nullptr, nullptr, v.data()));
        return v;
      };
      for (double u : {0.2, 0.5, 0.8}) {
        const double k = set.k_p.lo + u * width;
        Number grad = 0;
        ASSERT_TRUE(nlp.eval_grad_f(1, &k, true, &grad));
        const double fd_grad = (f(k + h) - f(k - h)) / (2 * h);
        worst_gradient =
            std::max(worst_gradient, std::abs(grad - fd_grad) / std::max(1.0, std::abs(fd_grad)));
        const std::vector<Number> j = jac(k), g_plus = g(k + h), g_minus = g(k - h);
        const std::vector<Number> j_plus = jac(k + h), j_minus = jac(k - h);
        double fd_hessian = 2 * cost.q2 * 0.7;  // obj_factor 0.7: the cost's part is exact
        for (Index i = 0; i < m; ++i) {
          const double fd_j = (g_plus[i] - g_minus[i]) / (2 * h);
          worst_jacobian =
              std::max(worst_jacobian, std::abs(j[i] - fd_j) / std::max(1.0, std::abs(fd_j)));
          fd_hessian += lambda[i] * (j_plus[i] - j_minus[i]) / (2 * h);
        }
        Number hessian = 0;
        ASSERT_TRUE(
            nlp.eval_h(1, &k, true, 0.7, m, lambda.data(), true, 1, nullptr, nullptr, &hessian));
        worst_hessian = std::max(
            worst_hessian, std::abs(hessian - fd_hessian) / std::max(1.0, std::abs(fd_hessian)));
        ++points;
      }
    }
  }
  testing::ReportMeasured("points checked", points);
  testing::ReportMeasured("worst relative gradient error", worst_gradient);
  testing::ReportMeasured("worst relative Jacobian error", worst_jacobian);
  testing::ReportMeasured("worst relative Hessian error", worst_hessian);
  EXPECT_EQ(points, 60);
  // Central differences of smooth polynomials: truncation O(h²) and rounding O(ε/h) both far
  // below 1e-5; a wrong factor (a missing 2, a sign) is O(1).
  EXPECT_LT(worst_gradient, 1e-6);
  EXPECT_LT(worst_jacobian, 1e-6);
  EXPECT_LT(worst_hessian, 1e-5);
}

TEST_F(PlannerTest, KneeWorkIsTheIntegralOfTheSquaredKneeVelocity) {
  const stumble::JointVelocityFit& knee = (*fits_)[5].joints[biped::kStanceKnee];
  const Cost work = Cost::KneeWork(knee);
  EXPECT_GE(work.q2, 0.0);
  for (double k : {0.0, 0.3, 1.0}) {
    double integral = 0.0;  // midpoint rule, fine grid
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
      const double v = knee.Velocity((i + 0.5) / n, k);
      integral += v * v / n;
    }
    EXPECT_NEAR(work(k), integral, 1e-6 * std::max(1.0, integral));
  }
}

// The sets here are of degree 3 in κ_p; the planner takes up to kMaxDegree (the fixed-size and
// the dynamic-size root solvers both): random X_R,poly of every degree against a dense grid.
TEST(PlannerFeasibleIntervals, EveryDegreeMatchesADenseGrid) {
  Rng rng = MakeRng(17);
  long mismatches = 0, grid_points = 0, boundaries = 0;
  for (int degree = 1; degree <= kMaxDegree; ++degree) {
    for (int trial = 0; trial < 20; ++trial) {
      reach::HeelStrikeSet set;
      set.k_p = {0.2, 0.6};
      set.poly.c = Eigen::Vector2d(UniformScalar(&rng, -0.2, 0.2), UniformScalar(&rng, -0.2, 0.2));
      set.poly.ids = {reach::kProsthesisFactor};
      set.poly.g.resize(2, degree);
      set.poly.e.resize(1, degree);
      for (int m = 0; m < degree; ++m) {
        set.poly.g.col(m) =
            Eigen::Vector2d(UniformScalar(&rng, -0.6, 0.6), UniformScalar(&rng, -0.6, 0.6));
        set.poly.e(0, m) = m + 1;
      }
      ConstraintPolytope square;  // |x| ≤ 0.3, |y| ≤ 0.3
      square.a.resize(4, 2);
      square.a << 1, 0, 0, 1, -1, 0, 0, -1;
      square.b = FacetValues::Constant(4, 0.3);
      const Constraint c(set, square);
      const FeasibleSet intervals = FeasibleIntervals(c);
      boundaries += static_cast<long>(intervals.size());
      mismatches += GridMismatches(c, intervals, 2000, &grid_points);
    }
  }
  testing::ReportMeasured("grid points checked", grid_points);
  EXPECT_GT(boundaries, 40);  // not vacuous: many draws have feasible intervals
  EXPECT_EQ(mismatches, 0);
}

TEST_F(PlannerTest, BadInputReturnsStatuses) {
  const ExactSolver exact;
  const reach::HeelStrikeSet set = Set(3, 5, 5);
  targetset::ConvexPolygon empty;
  EXPECT_EQ(PlanSubproblem(set, empty, Cost::Zero(), exact).status, PlanStatus::kBadInput);
  // A buffer far larger than X_T leaves no X_C.
  reach::HeelStrikeSet huge = set;
  huge.buffer.g = Eigen::Matrix2d::Identity() * 10.0;
  const PlanResult none = PlanSubproblem(huge, (*targets_)[3].target, Cost::Zero(), exact);
  EXPECT_EQ(none.status, PlanStatus::kEmptyConstraintSet);
  EXPECT_FALSE(none.detail.empty());
  IpoptSettings zero;
  zero.deadline = 0.0;
  const PlanResult no_time =
      PlanSubproblem(set, (*targets_)[3].target, Cost::Zero(), IpoptSolver(zero));
  EXPECT_EQ(no_time.status, PlanStatus::kBadInput);
  EXPECT_NE(no_time.detail.find("deadline"), std::string::npos);
  // An infeasible K̄h (every K̄p) is a status, not a crash: the widest K_h at the longest step.
  int infeasible = 0;
  for (int ip = 0; ip < 10; ++ip) {
    infeasible +=
        PlanSubproblem(Set(9, 9, ip), (*targets_)[9].target, Cost::Zero(), exact).status ==
        PlanStatus::kInfeasible;
  }
  testing::ReportMeasured("infeasible K_p subproblems at step 9, K_h 9", infeasible);
  EXPECT_THROW(Cost::Preferred(1.5), ContractViolation);
}

}  // namespace
}  // namespace triprtd::planner
