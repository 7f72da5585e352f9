#include "triprtd/gait/gait_optimizer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <sstream>

#include <Eigen/Core>
#include <unsupported/Eigen/AutoDiff>

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>

#include "hzd_transcription_internal.h"
#include "triprtd/common/check.h"

namespace triprtd::gait {
namespace {

using internal::kNumDecision;
using internal::Row;
using DecisionVector = Eigen::Matrix<double, kNumDecision, 1>;
using Ad = Eigen::AutoDiffScalar<Eigen::Matrix<double, kNumDecision, 1>>;
using AdVector = Eigen::Matrix<Ad, kNumDecision, 1>;
using Ipopt::Index;
using Ipopt::Number;

constexpr double kInfinity = 1e19;  // Ipopt's default nlp_upper_bound_inf
constexpr int kFeedforwardIntervals = 400;

void Bounds(Row kind, double torque_limit, double* lo, double* hi) {
  switch (kind) {
    case Row::kEqualZero:
      *lo = 0.0;
      *hi = 0.0;
      return;
    case Row::kAtMostZero:
      *lo = -kInfinity;
      *hi = 0.0;
      return;
    case Row::kAtLeastZero:
      *lo = 0.0;
      *hi = kInfinity;
      return;
    case Row::kTorque:
      *lo = -torque_limit;
      *hi = torque_limit;
      return;
  }
}

double MaxViolation(const internal::Transcription<double>& t, double torque_limit) {
  double worst = 0.0;
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    double lo = 0.0, hi = 0.0;
    Bounds(t.kinds[i], torque_limit, &lo, &hi);
    const double v = t.rows[i];
    if (!std::isfinite(v)) return std::numeric_limits<double>::infinity();
    worst = std::max({worst, lo - v, v - hi});
  }
  return worst;
}

const char* StatusName(Ipopt::ApplicationReturnStatus status) {
  switch (status) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    case Ipopt::Unrecoverable_Exception: return "Unrecoverable_Exception";
    case Ipopt::NonIpopt_Exception_Thrown: return "NonIpopt_Exception_Thrown";
    case Ipopt::Insufficient_Memory: return "Insufficient_Memory";
    case Ipopt::Internal_Error: return "Internal_Error";
  }
  return "unknown";
}

// Ipopt's view of the transcription: dense Jacobian from forward-mode AutoDiff, Hessian by
// Ipopt's limited-memory quasi-Newton update.
class GaitNlp final : public Ipopt::TNLP {
 public:
  GaitNlp(const biped::BipedModel& model, const GaitDesign& design, const DecisionVector& start)
      : model_(model), design_(design), start_(start) {
    rows_ = static_cast<int>(internal::Transcribe<double>(model_, design_, start_).rows.size());
  }

  const DecisionVector& solution() const { return solution_; }
  int rows() const { return rows_; }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = kNumDecision;
    m = rows_;
    nnz_jac_g = n * m;
    nnz_h_lag = 0;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l,
                       Number* g_u) override {
    for (Index i = 0; i < n; ++i) {
      x_l[i] = -2.0;  // Bézier coefficients [rad]
      x_u[i] = 2.0;
    }
    x_l[0] = 0.02;  // θ⁻ [rad]
    x_u[0] = 0.8;
    x_l[n - 1] = 1e-3;  // ζ⁻ [rad²/s²]
    x_u[n - 1] = 10.0;
    const internal::Transcription<double> t = internal::Transcribe<double>(model_, design_, start_);
    for (Index i = 0; i < m; ++i) Bounds(t.kinds[i], design_.torque_limit, &g_l[i], &g_u[i]);
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number*, Number*, Index,
                          bool init_lambda, Number*) override {
    if (!init_x || init_z || init_lambda) return false;
    for (Index i = 0; i < n; ++i) x[i] = start_[i];
    return true;
  }

  bool eval_f(Index, const Number* x, bool new_x, Number& obj_value) override {
    if (!Update(x, new_x)) return false;
    obj_value = cache_.cost.value();
    return std::isfinite(obj_value);
  }

  bool eval_grad_f(Index n, const Number* x, bool new_x, Number* grad_f) override {
    if (!Update(x, new_x)) return false;
    for (Index i = 0; i < n; ++i) grad_f[i] = cache_.cost.derivatives()[i];
    return true;
  }

  bool eval_g(Index, const Number* x, bool new_x, Index m, Number* g) override {
    if (!Update(x, new_x)) return false;
    for (Index i = 0; i < m; ++i) {
      g[i] = cache_.rows[i].value();
      if (!std::isfinite(g[i])) return false;
    }
    return true;
  }

  bool eval_jac_g(Index n, const Number* x, bool new_x, Index m, Index, Index* i_row, Index* j_col,
                  Number* values) override {
    if (values == nullptr) {
      for (Index r = 0, k = 0; r < m; ++r) {
        for (Index c = 0; c < n; ++c, ++k) {
          i_row[k] = r;
          j_col[k] = c;
        }
      }
      return true;
    }
    if (!Update(x, new_x)) return false;
    for (Index r = 0, k = 0; r < m; ++r) {
      for (Index c = 0; c < n; ++c, ++k) values[k] = cache_.rows[r].derivatives()[c];
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number*,
                         const Number*, Index, const Number*, const Number*, Number,
                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    for (Index i = 0; i < n; ++i) solution_[i] = x[i];
  }

 private:
  bool Update(const Number* x, bool new_x) {
    if (!new_x && has_cache_) return true;
    AdVector z;
    for (int i = 0; i < kNumDecision; ++i) z[i] = Ad(x[i], kNumDecision, i);
    cache_ = internal::Transcribe<Ad>(model_, design_, z);
    has_cache_ = static_cast<int>(cache_.rows.size()) == rows_;
    return has_cache_;
  }

  const biped::BipedModel& model_;
  const GaitDesign& design_;
  DecisionVector start_;
  DecisionVector solution_ = DecisionVector::Zero();
  int rows_ = 0;
  internal::Transcription<Ad> cache_;
  bool has_cache_ = false;
};

}  // namespace

void GaitDesign::Validate() const {
  TRIPRTD_THROW_UNLESS(step_length > 0 && std::isfinite(step_length),
                       "GaitDesign.step_length must be > 0 [m], got " << step_length);
  TRIPRTD_THROW_UNLESS(torque_limit > 0,
                       "GaitDesign.torque_limit must be > 0, got " << torque_limit);
  TRIPRTD_THROW_UNLESS(friction_coefficient > 0,
                       "GaitDesign.friction_coefficient must be > 0, got " << friction_coefficient);
  TRIPRTD_THROW_UNLESS(friction_margin > 0 && friction_margin <= 1,
                       "GaitDesign.friction_margin must be in (0, 1], got " << friction_margin);
  TRIPRTD_THROW_UNLESS(grid_intervals >= 4 && grid_intervals <= 400,
                       "GaitDesign.grid_intervals must be in [4, 400], got " << grid_intervals);
  TRIPRTD_THROW_UNLESS(max_zero_dynamics_multiplier > 0 && max_zero_dynamics_multiplier < 1,
                       "GaitDesign.max_zero_dynamics_multiplier must be in (0, 1), got "
                           << max_zero_dynamics_multiplier);
  TRIPRTD_THROW_UNLESS(min_phase_rate > 0, "GaitDesign.min_phase_rate must be > 0");
}

std::vector<double> StepLengths(double lo, double hi, int n) {
  TRIPRTD_THROW_UNLESS(n >= 1 && lo > 0 && hi >= lo, "StepLengths: bad range");
  std::vector<double> out;
  out.reserve(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) out.push_back(n == 1 ? lo : lo + (hi - lo) * i / (n - 1));
  return out;
}

GaitGuess GuessFromGait(const Gait& gait) {
  GaitGuess guess;
  guess.theta_minus = gait.theta_minus;
  guess.alpha = gait.alpha;
  guess.zeta_minus = gait.zeta_minus;
  return guess;
}

SolveReport EvaluateGuess(const biped::BipedModel& model, const GaitDesign& design,
                          const GaitGuess& guess, double* cost) {
  design.Validate();
  const internal::Transcription<double> t =
      internal::Transcribe<double>(model, design, internal::PackDecision(guess));
  SolveReport report;
  report.status = "evaluated";
  report.max_constraint_violation = MaxViolation(t, design.torque_limit);
  if (cost != nullptr) *cost = t.cost;
  return report;
}

Result<GaitSolution> OptimizeGait(const biped::BipedModel& model, const GaitDesign& design,
                                  const GaitGuess& guess) {
  design.Validate();
  const auto wall_start = std::chrono::steady_clock::now();
  const std::clock_t cpu_start = std::clock();
  Ipopt::SmartPtr<GaitNlp> nlp = new GaitNlp(model, design, internal::PackDecision(guess));
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetNumericValue("tol", design.ipopt_tol);
  app->Options()->SetNumericValue("constr_viol_tol", design.ipopt_constr_viol_tol);
  app->Options()->SetIntegerValue("max_iter", design.ipopt_max_iter);
  app->Options()->SetNumericValue("max_cpu_time", design.ipopt_max_cpu_time);
  app->Options()->SetIntegerValue("print_level", design.ipopt_print_level);
  app->Options()->SetStringValue("hessian_approximation", "limited-memory");
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  app->Options()->SetIntegerValue("limited_memory_max_history", 30);
  // Ipopt relaxes bounds by 1e-8·|bound| by default, i.e. 1e-6 N·m at a 100 N·m torque bound;
  // the returned gait must meet the bounds themselves.
  app->Options()->SetNumericValue("bound_relax_factor", 1e-10);
  // The cost is O(100) N²·m·s; bring it to O(1) so optimality and feasibility weigh alike.
  app->Options()->SetNumericValue("obj_scaling_factor", design.cost_scale);
  app->Options()->SetStringValue("sb", "yes");  // no banner
  // Initialize("") : the default would silently read ./ipopt.opt.
  if (app->Initialize("") != Ipopt::Solve_Succeeded) {
    return Fail("step length " + std::to_string(design.step_length) +
                " m: Ipopt failed to initialise");
  }
  const Ipopt::ApplicationReturnStatus status = app->OptimizeTNLP(nlp);

  GaitSolution solution;
  SolveReport& report = solution.report;
  report.status = StatusName(status);
  report.wall_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  report.cpu_time = static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
  if (Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics(); IsValid(stats)) {
    report.iterations = stats->IterationCount();
  }
  // Judge the result ourselves: check the constraints at the returned point (one Ipopt crash
  // here once exited 0, so a status alone is not evidence).
  const internal::Transcription<double> t =
      internal::Transcribe<double>(model, design, nlp->solution());
  report.max_constraint_violation = MaxViolation(t, design.torque_limit);
  report.converged = status == Ipopt::Solve_Succeeded && report.max_constraint_violation <= 1e-6;
  if (!report.converged) {
    std::ostringstream msg;
    msg << "no gait found for step length " << design.step_length << " m: Ipopt status "
        << report.status << " after " << report.iterations << " iterations, max constraint "
        << "violation " << report.max_constraint_violation;
    return Fail(msg.str());
  }
  solution.gait = internal::GaitFromTranscription(design, t);
  // A fine feedforward table from the same decision vector (the grid only discretises the
  // constraints; the gait itself is the Bézier curve and ζ).
  GaitDesign fine = design;
  fine.grid_intervals = kFeedforwardIntervals;
  const internal::Transcription<double> dense =
      internal::Transcribe<double>(model, fine, nlp->solution());
  solution.gait.feedforward.assign(dense.torques.begin(), dense.torques.end());
  return solution;
}

}  // namespace triprtd::gait
