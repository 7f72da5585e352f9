#include "triprtd/gait/gait_analysis.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "triprtd/biped/phase.h"

namespace triprtd::gait {
namespace {

using biped::BipedState;
using biped::Vec10;

// Steps per period: 1 for identical legs, 2 when the prosthetic shank differs.
int PeriodSteps(const biped::BipedModel& model) {
  const biped::LinkParams& a = model.params().tibia;
  const biped::LinkParams& b = model.params().prosthetic_tibia;
  return (a.mass == b.mass && a.com == b.com && a.inertia == b.inertia) ? 1 : 2;
}

Vec10 NominalScale(const Gait& gait) {
  Vec10 lo = Vec10::Constant(1e300), hi = Vec10::Constant(-1e300);
  for (int i = 0; i <= 100; ++i) {
    const double s = i / 100.0;
    const double theta = gait.theta_plus + s * (gait.theta_minus - gait.theta_plus);
    const GaitReference r = gait.ReferenceAt(theta);
    // ζ is not stored per phase; bound θ̇ by its values at the ends of the step.
    const double theta_rate = std::sqrt(2.0 * (s < 0.5 ? gait.zeta_plus : gait.zeta_minus));
    Vec10 x;
    x << r.q, r.dq_dtheta * theta_rate;
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  return (hi - lo).cwiseMax(Vec10::Constant(1e-2));
}

BipedState FromVector(const Vec10& x, bool prosthesis_in_stance) {
  BipedState s;
  s.q = x.head<5>();
  s.qd = x.tail<5>();
  s.prosthesis_in_stance = prosthesis_in_stance;
  return s;
}

std::string Describe(const biped::SimulationResult& r) {
  std::ostringstream out;
  out << biped::ToString(r.status);
  if (r.fell()) out << " (" << biped::ToString(r.fall_reason) << ": " << r.fall_detail << ")";
  return out.str();
}

}  // namespace

Result<biped::SimulationResult> SimulatePeriod(const biped::BipedModel& model, const Gait& gait,
                                               const BipedState& x, int steps,
                                               const AnalysisSettings& settings) {
  PhaseController controller(gait, settings.controller);
  biped::SimulatorConfig config = settings.simulator;
  config.max_steps = steps;
  config.max_time = steps * 3.0 * std::max(gait.step_time, 0.1) + 1.0;
  config.fall.nominal_step_time = std::max(gait.step_time, 0.1);
  biped::SimulationResult r = biped::Simulate(model, x, &controller, config);
  if (r.status != biped::SimulationResult::Status::kCompletedSteps) {
    return Fail("gait " + std::to_string(gait.step_length) + " m: " + Describe(r));
  }
  return r;
}

Result<GaitAnalysis> AnalyzeGait(const biped::BipedModel& model, const Gait& gait,
                                 const AnalysisSettings& settings) {
  const int period = PeriodSteps(model);
  const bool flag = true;  // the gait's fixed point starts on the prosthesis
  GaitAnalysis out;
  out.scale = NominalScale(gait);
  const Vec10 scale = out.scale;
  // P in scaled coordinates y = x / scale.
  auto step_map = [&](const Vec10& y, biped::SimulationResult* record) -> Result<Vec10> {
    Result<biped::SimulationResult> r =
        SimulatePeriod(model, gait, FromVector(y.cwiseProduct(scale), flag), period, settings);
    if (!r) return std::unexpected(r.error());
    if (record != nullptr) *record = *r;
    return Vec10(r->final_state.x().cwiseQuotient(scale));
  };
  auto jacobian_at = [&](const Vec10& y, Eigen::Matrix<double, 10, 10>* jac) -> Result<void> {
    for (int k = 0; k < 10; ++k) {
      Vec10 dy = Vec10::Zero();
      dy[k] = settings.fd_step;
      Result<Vec10> plus = step_map(y + dy, nullptr);
      Result<Vec10> minus = step_map(y - dy, nullptr);
      if (!plus || !minus) return std::unexpected((!plus ? plus : minus).error());
      jac->col(k) = (*plus - *minus) / (2.0 * settings.fd_step);
    }
    return {};
  };

  const Vec10 y_gait = gait.FixedPoint().x().cwiseQuotient(scale);
  Vec10 y = y_gait;
  Result<Vec10> py = step_map(y, nullptr);
  if (!py) return std::unexpected(py.error());
  double residual = (*py - y).cwiseAbs().maxCoeff();
  out.gait_step_residual = residual;
  // Newton on P(y) − y = 0 (the PD loop's orbit differs slightly from the HZD orbit because
  // the feedforward is tabulated).
  for (int it = 0; it < settings.newton_iterations && residual > 1e-9; ++it) {
    Eigen::Matrix<double, 10, 10> jac;
    if (Result<void> ok = jacobian_at(y, &jac); !ok) return std::unexpected(ok.error());
    const Vec10 step =
        (jac - Eigen::Matrix<double, 10, 10>::Identity()).fullPivLu().solve(-(*py - y));
    y += step;
    py = step_map(y, nullptr);
    if (!py) return std::unexpected(py.error());
    residual = (*py - y).cwiseAbs().maxCoeff();
    out.newton_iterations = it + 1;
  }
  out.fixed_point = FromVector(y.cwiseProduct(scale), flag);
  out.fixed_point_residual = residual;
  out.gait_to_fixed_point = (y - y_gait).cwiseAbs().maxCoeff();
  if (residual > settings.fixed_point_tolerance) {
    std::ostringstream msg;
    msg << "gait " << gait.step_length << " m: no fixed point of the step map (scaled residual "
        << residual << " after " << out.newton_iterations << " Newton iterations)";
    return Fail(msg.str());
  }

  if (Result<void> ok = jacobian_at(y, &out.jacobian); !ok) return std::unexpected(ok.error());
  const Eigen::EigenSolver<Eigen::Matrix<double, 10, 10>> eig(out.jacobian);
  for (int i = 0; i < 10; ++i) {
    out.multipliers.push_back(eig.eigenvalues()[i]);
    out.spectral_radius = std::max(out.spectral_radius, std::abs(eig.eigenvalues()[i]));
  }

  // Torques, contact and θ over the fixed-point step.
  AnalysisSettings sampled = settings;
  sampled.simulator.sample_interval = 0.002;
  Result<biped::SimulationResult> nominal =
      SimulatePeriod(model, gait, out.fixed_point, period, sampled);
  if (!nominal) return std::unexpected(nominal.error());
  out.max_abs_torque = 0.0;
  out.min_normal_force = 1e300;
  for (const biped::StepRecord& step : nominal->steps) {
    out.max_abs_torque = std::max(out.max_abs_torque, step.max_abs_torque);
    out.min_normal_force = std::min(out.min_normal_force, step.min_normal_force);
  }
  out.phase_monotonic = true;
  for (std::size_t i = 1; i < nominal->samples.size(); ++i) {
    const biped::Sample& a = nominal->samples[i - 1];
    const biped::Sample& b = nominal->samples[i];
    if (a.step_index == b.step_index && !(biped::Phase(b.x.q) > biped::Phase(a.x.q))) {
      out.phase_monotonic = false;
    }
  }

  // Perturbed starts: 50 steps from (1 ± p) q̇*.
  AnalysisSettings loose = settings;
  loose.simulator = biped::SimulatorConfig{};  // default tolerances: a long walk, not a derivative
  for (int sign : {+1, -1}) {
    BipedState x0 = out.fixed_point;
    x0.qd *= 1.0 + sign * settings.perturbation;
    Result<biped::SimulationResult> walk =
        SimulatePeriod(model, gait, x0, settings.perturbation_steps, loose);
    double distance = std::numeric_limits<double>::infinity();
    if (walk) {
      distance =
          (walk->final_state.x() - out.fixed_point.x()).cwiseQuotient(scale).cwiseAbs().maxCoeff();
    }
    (sign > 0 ? out.perturbed_distance_plus : out.perturbed_distance_minus) = distance;
  }
  out.perturbations_converged = out.perturbed_distance_plus <= settings.convergence_tolerance &&
                                out.perturbed_distance_minus <= settings.convergence_tolerance;
  return out;
}

}  // namespace triprtd::gait
