#pragma once
/// The online problem (17) of the paper for one (K̄h, K̄p) subproblem:
///   X_C = X_T ⊖ buffer          (Pontryagin difference, exact: shift every facet of X_T by
///                                the buffer zonotope's support function),
///   c_i(k_p) = a_i · X_R,poly(k_p) − b'_i < 0   for every facet i of X_C,
///   k_p* = argmin φ(k_p) over k_p ∈ K̄p with c(k_p) < 0.
/// c(k_p) < 0 implies X_R(k_p) ⊆ X_T (eq. 16). Two solvers behind one interface: the exact
/// feasible set (each c_i is a polynomial in k_p of degree ≤ 3; its real roots split K̄p into
/// pieces of constant sign — the fast path and the oracle) and Ipopt on (17) with analytic
/// derivatives and a CPU-time deadline.
///
/// Like the reachable sets (poly_zonotope.h), every type on the exact path is bounded
/// (compile-time capacities below): composing X_R and solving a subproblem on the exact path
/// never touch the heap (planner_allocation_test counts it).

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <boost/container/static_vector.hpp>
#include <boost/static_string/static_string.hpp>

#include "triprtd/planner/step_safety.h"
#include "triprtd/reach/heel_strike_set.h"
#include "triprtd/targetset/polygon_set.h"

namespace triprtd::planner {

inline constexpr int kMaxFacets = 128;  ///< facets of X_T (so of X_C) a subproblem holds
inline constexpr int kMaxDegree = 8;    ///< degree in κ_p of X_R,poly (the sets here: 3)
inline constexpr int kMaxDetail = 256;  ///< bytes of PlanResult::detail (the IDL's bound)
/// Rows of c(k_p): X_C's facets, then one per clearance slice (step_safety.h).
inline constexpr int kMaxRows = kMaxFacets + kMaxSlices;

using FacetNormals = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::ColMajor, kMaxFacets, 2>;
using FacetValues = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxRows, 1>;
/// A convex polygon's vertices: the clipped box has at most 4 + facets of them.
using PolygonVertices = boost::container::static_vector<Eigen::Vector2d, kMaxFacets + 4>;
/// Coefficients of a polynomial in κ_p, lowest degree first.
using Polynomial = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxDegree + 1, 1>;
/// Disjoint open intervals of k_p (at most one more than the roots of all rows).
using FeasibleSet =
    boost::container::static_vector<std::pair<double, double>, kMaxRows * kMaxDegree + 3>;

/// X_C in H-representation (rows of a are unit normals, as in X_T) and its vertices.
struct ConstraintPolytope {
  FacetNormals a;
  FacetValues b;
  PolygonVertices vertices;  ///< counter-clockwise; empty if X_C is empty
  bool empty() const { return vertices.size() < 3; }
};

/// X_T ⊖ buffer: b'_i = b_i − a_i·c_buf − Σ_j |a_i·g_buf,j|. Throws ContractViolation if X_T
/// has more than kMaxFacets facets (PlanSubproblem answers that as bad input).
ConstraintPolytope PontryaginDifference(const targetset::ConvexPolygon& target,
                                        const reach::Zonotope& buffer);

/// c(k_p) for one subproblem: row i is the polynomial a_i·X_R,poly − b'_i in κ_p for X_C's
/// facets, then h_s − y_s(κ_p) for each clearance slice s; and, with the knee limits, bounds
/// on k_p (step_safety.h).
class Constraint {
 public:
  /// `safety`: the step-safety constraints of the same subproblem (none: X_R ⊆ X_T alone).
  Constraint(const reach::HeelStrikeSet& set, ConstraintPolytope polytope,
             const SafetyRows* safety = nullptr);
  const ConstraintPolytope& polytope() const { return polytope_; }
  const reach::Subinterval& k_p() const { return k_p_; }
  int rows() const { return static_cast<int>(rows_.size()); }
  int facet_rows() const { return static_cast<int>(polytope_.b.size()); }
  /// The k_p the knee limits allow, within K̄p (all of K̄p without them); lo > hi: none.
  double k_lo() const { return k_lo_; }
  double k_hi() const { return k_hi_; }
  bool bounds_empty() const { return !(k_lo_ <= k_hi_); }
  bool has_safety() const { return has_safety_; }
  /// c(k_p) and, if asked, dc/dk_p. k_p must lie in K̄p (ContractViolation otherwise).
  FacetValues Values(double k_p, FacetValues* gradient = nullptr) const;
  /// d²c/dk_p² (for Ipopt's Hessian).
  FacetValues SecondDerivatives(double k_p) const;
  /// min_i −c_i(k_p) [m]: > 0 means X_R(k_p) ⊆ X_T (and the foot clears) with that much room;
  /// −∞ outside the knee limits' bounds.
  double Margin(double k_p) const;
  /// Coefficients of row i in κ_p, lowest degree first.
  const Polynomial& RowPolynomial(int i) const { return rows_[i]; }

 private:
  ConstraintPolytope polytope_;
  reach::Subinterval k_p_;
  double k_lo_, k_hi_;
  bool has_safety_ = false;
  boost::container::static_vector<Polynomial, kMaxRows> rows_;
};

/// φ(k_p) = q2 k_p² + q1 k_p + q0, convex (q2 ≥ 0).
struct Cost {
  enum class Kind { kZero, kPreferred, kKneeWork };
  Kind kind = Kind::kZero;
  double q2 = 0, q1 = 0, q0 = 0;
  static Cost Zero() { return {}; }
  /// (k_p − preferred)².
  static Cost Preferred(double preferred);
  /// ∫₀¹ (dq̃_p/dτ)² dτ of the prosthetic knee's fitted trajectory — a knee-work proxy,
  /// quadratic in k_p because the velocity is affine in it.
  static Cost KneeWork(const stumble::JointVelocityFit& knee);
  double operator()(double k) const { return (q2 * k + q1) * k + q0; }
};
const char* ToString(Cost::Kind kind);

enum class PlanStatus {
  kFeasible,            ///< k_p with c(k_p) < 0 found
  kEmptyConstraintSet,  ///< X_C is empty: the buffer alone does not fit in X_T
  kInfeasible,          ///< X_C is not empty but no k_p ∈ K̄p satisfies c < 0
  kDeadline,            ///< the solver ran out of time
  kBadInput,            ///< e.g. a non-positive deadline, an empty target set
};
const char* ToString(PlanStatus status);

struct PlanResult {
  PlanStatus status = PlanStatus::kBadInput;
  double k_p = 0;     ///< valid when feasible
  double margin = 0;  ///< min_i −c_i(k_p) [m] (> 0 when feasible)
  double cost = 0;
  int iterations = 0;
  boost::static_strings::static_string<kMaxDetail> detail;  ///< why, when not feasible
  bool feasible() const { return status == PlanStatus::kFeasible; }
};

/// The feasible set {k_p ∈ K̄p : c(k_p) < 0} as disjoint open intervals, exactly up to the
/// accuracy of the polynomial roots (Eigen's companion-matrix solver, polished by Newton).
FeasibleSet FeasibleIntervals(const Constraint& constraint);

class Solver {
 public:
  virtual ~Solver() = default;
  virtual const char* name() const = 0;
  virtual PlanResult Solve(const Constraint& constraint, const Cost& cost) const = 0;
};

/// Minimises the convex φ over the exact feasible intervals (for φ = 0: the midpoint of the
/// widest interval, the most robust choice).
class ExactSolver final : public Solver {
 public:
  const char* name() const override { return "exact"; }
  PlanResult Solve(const Constraint& constraint, const Cost& cost) const override;
};

struct IpoptSettings {
  double deadline = 0.075;  ///< max_cpu_time [s] (the paper's 75 ms); must be > 0
  /// Also stop when the steady clock passes this (a round's wall-clock deadline: a worker that
  /// shares a core gets less CPU time than wall time). Checked before each start and at every
  /// Ipopt iteration; none: the CPU-time budget alone.
  std::optional<std::chrono::steady_clock::time_point> wall_deadline;
  double constraint_margin = 1e-9;  ///< solves c ≤ −margin so the answer is strictly feasible
  int max_iter = 200;
};

/// Ipopt on (17): one variable, analytic gradient and Hessian. Ipopt 3.11 + MUMPS must not
/// solve in two threads at once (DESIGN.md §8), so solves in one process are serialised.
class IpoptSolver final : public Solver {
 public:
  explicit IpoptSolver(IpoptSettings settings = {});
  const char* name() const override { return "ipopt"; }
  PlanResult Solve(const Constraint& constraint, const Cost& cost) const override;

 private:
  IpoptSettings settings_;
};

/// The whole subproblem: X_C from X_T and the set's buffer, then the solver. An empty X_T or
/// an empty X_C come back as statuses.
/// `safety`: the step-safety constraints to certify with X_R ⊆ X_T (none: X_R ⊆ X_T alone).
PlanResult PlanSubproblem(const reach::HeelStrikeSet& set, const targetset::ConvexPolygon& target,
                          const Cost& cost, const Solver& solver,
                          const SafetyRows* safety = nullptr);

}  // namespace triprtd::planner
