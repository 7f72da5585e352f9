#include "triprtd/planner/planner.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

#include <unsupported/Eigen/Polynomials>

#include "triprtd/common/check.h"

namespace triprtd::planner {
namespace {

double Horner(const Polynomial& p, double x) {
  double v = 0.0;
  for (int m = static_cast<int>(p.size()) - 1; m >= 0; --m) v = v * x + p[m];
  return v;
}

double HornerDerivative(const Polynomial& p, double x) {
  double v = 0.0;
  for (int m = static_cast<int>(p.size()) - 1; m >= 1; --m) v = v * x + m * p[m];
  return v;
}

double HornerSecond(const Polynomial& p, double x) {
  double v = 0.0;
  for (int m = static_cast<int>(p.size()) - 1; m >= 2; --m) v = v * x + m * (m - 1) * p[m];
  return v;
}

// Keeps the polygon's part with n·x ≤ d (Sutherland–Hodgman on a convex polygon).
PolygonVertices Clip(const PolygonVertices& poly, const Eigen::Vector2d& n, double d) {
  PolygonVertices out;
  for (size_t i = 0; i < poly.size(); ++i) {
    const Eigen::Vector2d& p = poly[i];
    const Eigen::Vector2d& q = poly[(i + 1) % poly.size()];
    const double fp = n.dot(p) - d, fq = n.dot(q) - d;
    if (fp <= 0) out.push_back(p);
    if ((fp < 0 && fq > 0) || (fp > 0 && fq < 0)) out.push_back(p + (q - p) * (fp / (fp - fq)));
  }
  return out;
}

double Area(const PolygonVertices& v) {
  double a = 0.0;
  for (size_t i = 0; i < v.size(); ++i) {
    const Eigen::Vector2d& p = v[i];
    const Eigen::Vector2d& q = v[(i + 1) % v.size()];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return 0.5 * a;
}

// Real roots of p (degree `Degree`, leading coefficient nonzero) by Eigen's companion-matrix
// solver at a fixed size (so on the stack) up to kMaxFixedDegree, which covers the sets this
// project builds (degree 3); above it a dynamic-size solver, which allocates. Each fixed size
// is a full eigen-solver instantiation (~10 s of compile time apiece), hence the cut.
using Roots = boost::container::static_vector<double, kMaxDegree>;
constexpr int kMaxFixedDegree = 3;
template <int Degree>
void RealRootsOfDegree(const Polynomial& p, Roots* roots) {
  Eigen::PolynomialSolver<double, Degree> solver;
  solver.compute(Eigen::Matrix<double, Degree + 1, 1>(p.head<Degree + 1>()));
  solver.realRoots(*roots, 1e-7);
}
void RealRootsOfAnyDegree(const Polynomial& p, Roots* roots) {
  Eigen::PolynomialSolver<double, Eigen::Dynamic> solver;
  solver.compute(Eigen::VectorXd(p));
  solver.realRoots(*roots, 1e-7);
}
template <int... Degrees>
constexpr std::array<void (*)(const Polynomial&, Roots*), sizeof...(Degrees) + 1> RootSolvers(
    std::integer_sequence<int, Degrees...> /*unused*/) {
  return {nullptr, &RealRootsOfDegree<Degrees + 1>...};
}
constexpr auto kRootSolvers = RootSolvers(std::make_integer_sequence<int, kMaxFixedDegree>{});
void RealRoots(const Polynomial& p, int degree, Roots* roots) {
  if (degree <= kMaxFixedDegree) {
    kRootSolvers[degree](p, roots);
  } else {
    RealRootsOfAnyDegree(p, roots);
  }
}

}  // namespace

ConstraintPolytope PontryaginDifference(const targetset::ConvexPolygon& target,
                                        const reach::Zonotope& buffer) {
  TRIPRTD_THROW_UNLESS(buffer.c.size() == 2 && buffer.g.rows() == 2,
                       "PontryaginDifference: the buffer is not 2-D");
  TRIPRTD_THROW_UNLESS(target.a.rows() <= kMaxFacets, "PontryaginDifference: X_T has "
                                                          << target.a.rows()
                                                          << " facets, the planner holds at most "
                                                          << kMaxFacets);
  ConstraintPolytope out;
  out.a = target.a;
  out.b.resize(target.b.size());
  for (int i = 0; i < target.a.rows(); ++i) {
    const Eigen::Vector2d n = target.a.row(i).transpose();
    out.b[i] = target.b[i] - n.dot(buffer.c) - (n.transpose() * buffer.g).cwiseAbs().sum();
  }
  if (target.vertices.size() < 3) return out;
  // Vertices: clip a box around the target (shifted by the buffer centre) by every facet.
  Eigen::Vector2d lo = target.vertices[0], hi = lo;
  for (const Eigen::Vector2d& v : target.vertices) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  lo -= buffer.c + Eigen::Vector2d::Constant(1.0);
  hi -= buffer.c - Eigen::Vector2d::Constant(1.0);
  PolygonVertices poly = {lo, {hi.x(), lo.y()}, hi, {lo.x(), hi.y()}};
  for (int i = 0; i < out.a.rows() && !poly.empty(); ++i) {
    poly = Clip(poly, out.a.row(i).transpose(), out.b[i]);
  }
  if (poly.size() >= 3 && Area(poly) > 0.0) out.vertices = std::move(poly);
  return out;
}

Constraint::Constraint(const reach::HeelStrikeSet& set, ConstraintPolytope polytope,
                       const SafetyRows* safety)
    : polytope_(std::move(polytope)), k_p_(set.k_p), k_lo_(set.k_p.lo), k_hi_(set.k_p.hi) {
  const reach::PolyZonotope& poly = set.poly;
  TRIPRTD_THROW_UNLESS(
      poly.dim() == 2 && poly.independent() == 0 &&
          (poly.ids.empty() || (poly.ids.size() == 1 && poly.ids[0] == reach::kProsthesisFactor)),
      "Constraint: X_R,poly must be 2-D and depend on κ_p alone");
  int degree = 0;
  for (int i = 0; i < poly.dependent(); ++i) degree = std::max(degree, poly.e(0, i));
  TRIPRTD_THROW_UNLESS(degree <= kMaxDegree, "Constraint: X_R,poly has degree "
                                                 << degree << " in κ_p, the planner holds at most "
                                                 << kMaxDegree);
  // X_R,poly(κ) = Σ_m p.col(m) κ^m
  using Coefficients = Eigen::Matrix<double, 2, Eigen::Dynamic, Eigen::ColMajor, 2, kMaxDegree + 1>;
  Coefficients p = Coefficients::Zero(2, degree + 1);
  p.col(0) = poly.c;
  for (int i = 0; i < poly.dependent(); ++i) p.col(poly.e(0, i)) += poly.g.col(i);
  for (int i = 0; i < polytope_.a.rows(); ++i) {
    Polynomial row = (polytope_.a.row(i) * p).transpose();
    row[0] -= polytope_.b[i];
    rows_.push_back(row);
  }
  if (safety == nullptr) return;
  has_safety_ = true;
  if (safety->knee) {
    k_lo_ = std::max(k_lo_, safety->k_lo);
    k_hi_ = std::min(k_hi_, safety->k_hi);
  }
  for (const ClearanceSlice& s : safety->clearance) {
    // y ≥ lower(κ_p) > required  ⇔  required − lower(κ_p) < 0.
    Polynomial row = Polynomial::Zero(3);
    row[0] = s.required - s.lower[0];
    row[1] = -s.lower[1];
    row[2] = -s.lower[2];
    rows_.push_back(row);
  }
}

FacetValues Constraint::Values(double k_p, FacetValues* gradient) const {
  TRIPRTD_THROW_UNLESS(
      std::isfinite(k_p) && k_p >= k_p_.lo - 1e-12 && k_p <= k_p_.hi + 1e-12,
      "Constraint: k_p " << k_p << " outside [" << k_p_.lo << ", " << k_p_.hi << "]");
  const double kappa = std::clamp(k_p_.Factor(k_p), -1.0, 1.0);
  FacetValues c(rows());
  if (gradient) gradient->resize(rows());
  for (int i = 0; i < rows(); ++i) {
    c[i] = Horner(rows_[i], kappa);
    if (gradient)
      (*gradient)[i] = k_p_.radius() > 0 ? HornerDerivative(rows_[i], kappa) / k_p_.radius() : 0.0;
  }
  return c;
}

FacetValues Constraint::SecondDerivatives(double k_p) const {
  Values(k_p);  // the range check
  const double kappa = std::clamp(k_p_.Factor(k_p), -1.0, 1.0), r = k_p_.radius();
  FacetValues out(rows());
  for (int i = 0; i < rows(); ++i) out[i] = r > 0 ? HornerSecond(rows_[i], kappa) / (r * r) : 0.0;
  return out;
}

double Constraint::Margin(double k_p) const {
  const FacetValues c = Values(k_p);  // the range check first
  if (!(k_p >= k_lo_ && k_p <= k_hi_)) return -std::numeric_limits<double>::infinity();
  return rows() ? -c.maxCoeff() : std::numeric_limits<double>::infinity();
}

Cost Cost::Preferred(double preferred) {
  TRIPRTD_THROW_UNLESS(std::isfinite(preferred) && preferred >= 0.0 && preferred <= 1.0,
                       "Cost::Preferred: preferred k_p must be in [0, 1], got " << preferred);
  Cost c;
  c.kind = Kind::kPreferred;
  c.q2 = 1.0;
  c.q1 = -2.0 * preferred;
  c.q0 = preferred * preferred;
  return c;
}

Cost Cost::KneeWork(const stumble::JointVelocityFit& knee) {
  // v(τ; k) = v0(τ) + k v1(τ); ∫ v² = ∫ v0² + 2k ∫ v0 v1 + k² ∫ v1², by 5-point Gauss–Legendre
  // on each piece (exact: the integrands are polynomials of degree ≤ 8).
  static const double x[5] = {-0.9061798459386640, -0.5384693101056831, 0.0, 0.5384693101056831,
                              0.9061798459386640};
  static const double w[5] = {0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                              0.4786286704993665, 0.2369268850561891};
  Cost c;
  c.kind = Kind::kKneeWork;
  for (const auto& [a, b] : {std::pair{0.0, 0.5}, std::pair{0.5, 1.0}}) {
    for (int i = 0; i < 5; ++i) {
      // Nudge the nodes inside so each lands on its own piece of the fit.
      const double tau = std::clamp(0.5 * (a + b) + 0.5 * (b - a) * x[i], a + 1e-12, b - 1e-12);
      const double v0 = knee.Velocity(tau, 0.0), v1 = knee.Velocity(tau, 1.0) - v0;
      const double weight = 0.5 * (b - a) * w[i];
      c.q0 += weight * v0 * v0;
      c.q1 += weight * 2.0 * v0 * v1;
      c.q2 += weight * v1 * v1;
    }
  }
  return c;
}

const char* ToString(Cost::Kind kind) {
  switch (kind) {
    case Cost::Kind::kZero: return "zero";
    case Cost::Kind::kPreferred: return "preferred";
    case Cost::Kind::kKneeWork: return "knee_work";
  }
  return "unknown";
}

const char* ToString(PlanStatus status) {
  switch (status) {
    case PlanStatus::kFeasible: return "feasible";
    case PlanStatus::kEmptyConstraintSet: return "empty_constraint_set";
    case PlanStatus::kInfeasible: return "infeasible";
    case PlanStatus::kDeadline: return "deadline";
    case PlanStatus::kBadInput: return "bad_input";
  }
  return "unknown";
}

FeasibleSet FeasibleIntervals(const Constraint& constraint) {
  if (constraint.bounds_empty()) return {};
  const reach::Subinterval& k = constraint.k_p();
  // The knee limits' bounds in κ (±1 without them).
  const double kappa_lo = k.radius() > 0 ? (constraint.k_lo() - k.mid()) / k.radius() : -1.0;
  const double kappa_hi = k.radius() > 0 ? (constraint.k_hi() - k.mid()) / k.radius() : 1.0;
  // Breakpoints in κ: ±1, the bounds and every real root in (−1, 1) of every row.
  boost::container::static_vector<double, 4 + kMaxRows* kMaxDegree> points = {-1.0, 1.0};
  for (double b : {kappa_lo, kappa_hi}) {
    if (b > -1.0 && b < 1.0) points.push_back(b);
  }
  for (int i = 0; i < constraint.rows(); ++i) {
    Polynomial p = constraint.RowPolynomial(i);
    int degree = static_cast<int>(p.size()) - 1;
    while (degree > 0 && p[degree] == 0.0) --degree;
    if (degree == 0) continue;
    p.conservativeResize(degree + 1);
    Roots roots;
    RealRoots(p, degree, &roots);
    for (double r : roots) {
      for (int it = 0; it < 3; ++it) {  // Newton polish
        const double d = HornerDerivative(p, r);
        if (d != 0.0) r -= Horner(p, r) / d;
      }
      if (r > -1.0 && r < 1.0) points.push_back(r);
    }
  }
  std::sort(points.begin(), points.end());
  auto feasible_at = [&](double kappa) {
    if (kappa < kappa_lo || kappa > kappa_hi) return false;
    for (int i = 0; i < constraint.rows(); ++i) {
      if (!(Horner(constraint.RowPolynomial(i), kappa) < 0.0)) return false;
    }
    return true;
  };
  FeasibleSet out;
  for (size_t s = 0; s + 1 < points.size(); ++s) {
    const double a = points[s], b = points[s + 1];
    if (!(b > a) || !feasible_at(0.5 * (a + b))) continue;
    const double lo = k.mid() + k.radius() * a, hi = k.mid() + k.radius() * b;
    if (!out.empty() && out.back().second == lo && feasible_at(a)) {
      out.back().second = hi;  // the break point itself is feasible: one interval
    } else {
      out.emplace_back(lo, hi);
    }
  }
  return out;
}

PlanResult ExactSolver::Solve(const Constraint& constraint, const Cost& cost) const {
  PlanResult out;
  const FeasibleSet intervals = FeasibleIntervals(constraint);
  if (intervals.empty()) {
    out.status = PlanStatus::kInfeasible;
    char text[kMaxDetail];  // formatted like std::to_string, without the heap
    if (constraint.bounds_empty()) {
      std::snprintf(text, sizeof text, "no k_p in [%f, %f] keeps the knee inside its limits",
                    constraint.k_p().lo, constraint.k_p().hi);
    } else {
      std::snprintf(
          text, sizeof text, "no k_p in [%f, %f] keeps X_R inside X_T%s", constraint.k_p().lo,
          constraint.k_p().hi,
          constraint.has_safety() ? " with the knee limits and the foot's clearance" : "");
    }
    out.detail = text;
    return out;
  }
  double best_cost = std::numeric_limits<double>::infinity(), best_k = 0.0, best_width = -1.0;
  for (const auto& [lo, hi] : intervals) {
    double k;
    if (cost.kind == Cost::Kind::kZero) {
      if (hi - lo <= best_width) continue;
      best_width = hi - lo;
      best_k = 0.5 * (lo + hi);
      best_cost = 0.0;
      continue;
    }
    // Convex quadratic on an open interval: its minimiser, kept a hair inside.
    const double inset = std::min(1e-9, 0.25 * (hi - lo));
    const double unconstrained = cost.q2 > 0 ? -cost.q1 / (2 * cost.q2) : (cost.q1 > 0 ? lo : hi);
    k = std::clamp(unconstrained, lo + inset, hi - inset);
    if (cost(k) < best_cost) {
      best_cost = cost(k);
      best_k = k;
    }
  }
  out.k_p = best_k;
  out.margin = constraint.Margin(best_k);
  if (!(out.margin > 0.0)) {  // numerically at an edge: take the interval's midpoint
    for (const auto& [lo, hi] : intervals) {
      if (best_k >= lo && best_k <= hi) out.k_p = 0.5 * (lo + hi);
    }
    out.margin = constraint.Margin(out.k_p);
  }
  out.cost = cost(out.k_p);
  out.status = out.margin > 0.0 ? PlanStatus::kFeasible : PlanStatus::kInfeasible;
  if (!out.feasible())
    out.detail = "feasible intervals too narrow to hold a strictly feasible point";
  return out;
}

PlanResult PlanSubproblem(const reach::HeelStrikeSet& set, const targetset::ConvexPolygon& target,
                          const Cost& cost, const Solver& solver, const SafetyRows* safety) {
  PlanResult out;
  if (target.vertices.size() < 3 || target.a.rows() < 3) {
    out.status = PlanStatus::kBadInput;
    out.detail = "empty target set";
    return out;
  }
  if (target.a.rows() > kMaxFacets) {
    out.status = PlanStatus::kBadInput;
    out.detail = "the target set has more facets than the planner holds (kMaxFacets)";
    return out;
  }
  ConstraintPolytope xc = PontryaginDifference(target, set.buffer);
  if (xc.empty()) {
    out.status = PlanStatus::kEmptyConstraintSet;
    out.detail = "X_T ⊖ buffer is empty: the k_p-independent part of X_R does not fit in X_T";
    return out;
  }
  return solver.Solve(Constraint(set, std::move(xc), safety), cost);
}

}  // namespace triprtd::planner
