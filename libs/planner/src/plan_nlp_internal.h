#pragma once
// Problem (17) as Ipopt's TNLP: min φ(k_p) s.t. c(k_p) ≤ −margin, k_p ∈ K̄p, with the exact
// gradient, constraint Jacobian and Lagrangian Hessian (one variable). Private to libs/planner;
// tests/libs/planner checks the derivatives against finite differences.
#include <algorithm>
#include <chrono>
#include <optional>

#include <IpTNLP.hpp>

#include "triprtd/planner/planner.h"

namespace triprtd::planner::internal {

using Ipopt::Index;
using Ipopt::Number;

class PlanNlp final : public Ipopt::TNLP {
 public:
  /// `wall_deadline`: Ipopt is stopped at its next iteration once the steady clock passes it
  /// (max_cpu_time counts CPU time only, which a process sharing a core spends slower).
  PlanNlp(const Constraint& constraint, const Cost& cost, double start, double margin,
          std::optional<std::chrono::steady_clock::time_point> wall_deadline = std::nullopt)
      : constraint_(constraint),
        cost_(cost),
        start_(start),
        margin_(margin),
        wall_deadline_(wall_deadline) {}

  double solution() const { return solution_; }
  /// True if the wall-clock deadline stopped the solve.
  bool stopped_by_wall_clock() const { return stopped_by_wall_clock_; }

  bool intermediate_callback(Ipopt::AlgorithmMode, Index, Number, Number, Number, Number, Number,
                             Number, Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    if (wall_deadline_ && std::chrono::steady_clock::now() >= *wall_deadline_) {
      stopped_by_wall_clock_ = true;
      return false;  // Ipopt returns User_Requested_Stop
    }
    return true;
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = 1;
    m = constraint_.rows();
    nnz_jac_g = m;
    nnz_h_lag = 1;
    index_style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    x_l[0] = constraint_.k_lo();  // K̄p, narrowed by the knee limits
    x_u[0] = constraint_.k_hi();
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
    const FacetValues c = constraint_.Values(Clamp(x[0]));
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
    FacetValues gradient;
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
    const FacetValues second = constraint_.SecondDerivatives(Clamp(x[0]));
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
  double Clamp(double k) const { return std::clamp(k, constraint_.k_lo(), constraint_.k_hi()); }

  const Constraint& constraint_;
  const Cost& cost_;
  double start_, margin_;
  std::optional<std::chrono::steady_clock::time_point> wall_deadline_;
  double solution_ = 0.0;
  bool stopped_by_wall_clock_ = false;
};

}  // namespace triprtd::planner::internal
