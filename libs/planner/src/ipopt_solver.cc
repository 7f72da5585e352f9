// Ipopt on problem (17): min φ(k_p) s.t. c(k_p) ≤ −margin, k_p ∈ K̄p.
#include <chrono>
#include <cmath>
#include <mutex>

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include "triprtd/common/check.h"
#include "triprtd/planner/planner.h"

namespace triprtd::planner {
namespace {

using Ipopt::Index;
using Ipopt::Number;

// Ipopt 3.11.9 with MUMPS crashes when two threads solve at once (DESIGN.md §8).
std::mutex& IpoptMutex() {
  static std::mutex mutex;
  return mutex;
}

class PlanNlp final : public Ipopt::TNLP {
 public:
  PlanNlp(const Constraint& constraint, const Cost& cost, double start, double margin)
      : constraint_(constraint), cost_(cost), start_(start), margin_(margin) {}

  double solution() const { return solution_; }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = 1;
    m = constraint_.rows();
    nnz_jac_g = m;
    nnz_h_lag = 1;
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index, Number* x_l, Number* x_u, Index m, Number* g_l, Number* g_u) override {
    x_l[0] = constraint_.k_p().lo;
    x_u[0] = constraint_.k_p().hi;
    for (Index i = 0; i < m; ++i) {
      g_l[i] = -2e19;  // no lower bound
      g_u[i] = -margin_;
    }
    return true;
  }
  bool get_starting_point(Index, bool init_x, Number* x, bool, Number*, Number*, Index, bool,
                          Number*) override {
    if (init_x) x[0] = start_;
    return true;
  }
  bool eval_f(Index, const Number* x, bool, Number& f) override {
    f = cost_(x[0]);
    return true;
  }
  bool eval_grad_f(Index, const Number* x, bool, Number* g) override {
    g[0] = 2 * cost_.q2 * x[0] + cost_.q1;
    return true;
  }
  bool eval_g(Index, const Number* x, bool, Index m, Number* g) override {
    const Eigen::VectorXd c = constraint_.Values(Clamp(x[0]));
    for (Index i = 0; i < m; ++i) g[i] = c[i];
    return true;
  }
  bool eval_jac_g(Index, const Number* x, bool, Index m, Index, Index* rows, Index* cols,
                  Number* values) override {
    if (values == nullptr) {
      for (Index i = 0; i < m; ++i) {
        rows[i] = i;
        cols[i] = 0;
      }
      return true;
    }
    Eigen::VectorXd gradient;
    constraint_.Values(Clamp(x[0]), &gradient);
    for (Index i = 0; i < m; ++i) values[i] = gradient[i];
    return true;
  }
  bool eval_h(Index, const Number* x, bool, Number obj_factor, Index m, const Number* lambda, bool,
              Index, Index* rows, Index* cols, Number* values) override {
    if (values == nullptr) {
      rows[0] = 0;
      cols[0] = 0;
      return true;
    }
    const Eigen::VectorXd second = constraint_.SecondDerivatives(Clamp(x[0]));
    double h = obj_factor * 2 * cost_.q2;
    for (Index i = 0; i < m; ++i) h += lambda[i] * second[i];
    values[0] = h;
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Index, const Number* x, const Number*, const Number*,
                         Index, const Number*, const Number*, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    solution_ = x[0];
  }

 private:
  // Ipopt may probe a hair outside the bounds (bound_relax_factor); the sets are defined on K̄p.
  double Clamp(double k) const { return std::clamp(k, constraint_.k_p().lo, constraint_.k_p().hi); }

  const Constraint& constraint_;
  const Cost& cost_;
  double start_, margin_;
  double solution_ = 0.0;
};

}  // namespace

IpoptSolver::IpoptSolver(IpoptSettings settings) : settings_(settings) {}

PlanResult IpoptSolver::Solve(const Constraint& constraint, const Cost& cost) const {
  PlanResult out;
  if (!(settings_.deadline > 0.0) || !std::isfinite(settings_.deadline)) {
    out.status = PlanStatus::kBadInput;
    out.detail = "deadline must be > 0 s, got " + std::to_string(settings_.deadline);
    return out;
  }
  std::lock_guard<std::mutex> lock(IpoptMutex());
  const auto start = std::chrono::steady_clock::now();
  // One application per process, reused: creating and initialising one costs more than a solve.
  static Ipopt::SmartPtr<Ipopt::IpoptApplication> app = [] {
    Ipopt::SmartPtr<Ipopt::IpoptApplication> a = IpoptApplicationFactory();
    a->Options()->SetIntegerValue("print_level", 0);
    a->Options()->SetStringValue("sb", "yes");
    a->Options()->SetNumericValue("tol", 1e-10);
    a->Options()->SetNumericValue("bound_relax_factor", 0.0);
    // Initialize("") : the default would silently read ./ipopt.opt.
    return a->Initialize("") == Ipopt::Solve_Succeeded ? a : Ipopt::SmartPtr<Ipopt::IpoptApplication>();
  }();
  if (!Ipopt::IsValid(app)) {
    out.status = PlanStatus::kBadInput;
    out.detail = "Ipopt failed to initialise";
    return out;
  }
  app->Options()->SetIntegerValue("max_iter", settings_.max_iter);
  // The feasible set may be a union of intervals: start at the middle, then at the quarter
  // points, while time is left (each start gets the remaining CPU time as its limit).
  const reach::Subinterval& k = constraint.k_p();
  bool deadline_hit = false;
  for (double t : {0.5, 0.25, 0.75, 0.05, 0.95}) {
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double left = settings_.deadline - elapsed;
    if (left <= 0.0) {
      deadline_hit = true;
      break;
    }
    app->Options()->SetNumericValue("max_cpu_time", left);
    Ipopt::SmartPtr<PlanNlp> nlp = new PlanNlp(constraint, cost, k.lo + t * (k.hi - k.lo), settings_.constraint_margin);
    const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(nlp);
    if (Ipopt::IsValid(app->Statistics())) out.iterations += app->Statistics()->IterationCount();
    if (status == Ipopt::Maximum_CpuTime_Exceeded) {
      deadline_hit = true;
      break;
    }
    if (status == Ipopt::Solve_Succeeded || status == Ipopt::Solved_To_Acceptable_Level) {
      const double k_p = std::clamp(nlp->solution(), k.lo, k.hi);
      const double margin = constraint.Margin(k_p);
      if (margin > 0.0) {
        out.status = PlanStatus::kFeasible;
        out.k_p = k_p;
        out.margin = margin;
        out.cost = cost(k_p);
        return out;
      }
    }
  }
  out.status = deadline_hit ? PlanStatus::kDeadline : PlanStatus::kInfeasible;
  out.detail = deadline_hit ? "Ipopt ran out of its " + std::to_string(settings_.deadline) + " s"
                            : "Ipopt found no feasible k_p from 5 starts";
  return out;
}

}  // namespace triprtd::planner
