// Ipopt on problem (17): min φ(k_p) s.t. c(k_p) ≤ −margin, k_p ∈ K̄p.
#include <chrono>
#include <cmath>
#include <mutex>

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>

#include "plan_nlp_internal.h"
#include "triprtd/common/check.h"
#include "triprtd/planner/planner.h"

namespace triprtd::planner {
namespace {

using internal::PlanNlp;

// Ipopt 3.11.9 with MUMPS crashes when two threads solve at once (DESIGN.md §8).
std::mutex& IpoptMutex() {
  static std::mutex mutex;
  return mutex;
}

}  // namespace

IpoptSolver::IpoptSolver(IpoptSettings settings) : settings_(settings) {}

PlanResult IpoptSolver::Solve(const Constraint& constraint, const Cost& cost) const {
  PlanResult out;
  if (!(settings_.deadline > 0.0) || !std::isfinite(settings_.deadline)) {
    out.status = PlanStatus::kBadInput;
    out.detail = "deadline must be > 0 s, got " + std::to_string(settings_.deadline);
    return out;
  }
  if (constraint.bounds_empty()) {
    out.status = PlanStatus::kInfeasible;
    out.detail = "no k_p in K_p keeps the knee inside its limits";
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
    return a->Initialize("") == Ipopt::Solve_Succeeded ? a
                                                       : Ipopt::SmartPtr<Ipopt::IpoptApplication>();
  }();
  if (!Ipopt::IsValid(app)) {
    out.status = PlanStatus::kBadInput;
    out.detail = "Ipopt failed to initialise";
    return out;
  }
  app->Options()->SetIntegerValue("max_iter", settings_.max_iter);
  // The feasible set may be a union of intervals: start at the middle, then at the quarter
  // points, while time is left (each start gets the remaining CPU time as its limit).
  // K̄p, narrowed by the knee limits.
  const reach::Subinterval k{constraint.k_lo(), constraint.k_hi()};
  bool deadline_hit = false;
  for (double t : {0.5, 0.25, 0.75, 0.05, 0.95}) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double left = settings_.deadline - elapsed;
    if (left <= 0.0 ||
        (settings_.wall_deadline && std::chrono::steady_clock::now() >= *settings_.wall_deadline)) {
      deadline_hit = true;
      break;
    }
    app->Options()->SetNumericValue("max_cpu_time", left);
    Ipopt::SmartPtr<PlanNlp> nlp =
        new PlanNlp(constraint, cost, k.lo + t * (k.hi - k.lo), settings_.constraint_margin,
                    settings_.wall_deadline);
    const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(nlp);
    if (Ipopt::IsValid(app->Statistics())) out.iterations += app->Statistics()->IterationCount();
    if (status == Ipopt::Maximum_CpuTime_Exceeded || nlp->stopped_by_wall_clock()) {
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
  out.detail = deadline_hit ? "Ipopt ran out of its " + std::to_string(settings_.deadline) +
                                  " s (CPU time) or passed the round's wall-clock deadline"
                            : "Ipopt found no feasible k_p from 5 starts";
  return out;
}

}  // namespace triprtd::planner
