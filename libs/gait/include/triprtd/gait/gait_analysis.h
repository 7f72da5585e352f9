#pragma once
/// Checks of a gait on the full hybrid model under the nominal phase-based controller: the
/// fixed point of the step map (Newton from the gait's own post-impact state), the Poincaré
/// multipliers (finite-difference Jacobian of the step map — a check, not part of any NLP),
/// and recovery from perturbations.

#include <complex>
#include <vector>

#include <Eigen/Core>

#include "triprtd/biped/hybrid_simulator.h"
#include "triprtd/common/result.h"
#include "triprtd/gait/gait.h"
#include "triprtd/gait/phase_controller.h"

namespace triprtd::gait {

struct AnalysisSettings {
  PhaseControllerConfig controller;
  biped::SimulatorConfig simulator = [] {
    biped::SimulatorConfig c;
    c.rel_tol = c.abs_tol = 1e-11;  // the step map is differentiated numerically
    return c;
  }();
  double fd_step = 1e-6;  ///< central-difference step on the scaled state [-]
  int newton_iterations = 8;
  double fixed_point_tolerance = 1e-4;  ///< scaled max-norm of P(x) − x
  int perturbation_steps = 50;
  double perturbation = 0.05;           ///< relative velocity perturbation (±)
  double convergence_tolerance = 1e-3;  ///< scaled distance to x* after perturbation_steps
};

struct GaitAnalysis {
  biped::BipedState fixed_point;    ///< post-impact state x* with P(x*) = x*
  double fixed_point_residual = 0;  ///< scaled ‖P(x*) − x*‖∞
  /// Scaled ‖P(x_gait) − x_gait‖∞: one full-model step from the gait's own post-impact state.
  double gait_step_residual = 0;
  double gait_to_fixed_point = 0;  ///< scaled ‖x*_gait − x*‖∞ (the HZD orbit vs the PD loop)
  int newton_iterations = 0;
  biped::Vec10 scale;                      ///< nominal range of each state component
  Eigen::Matrix<double, 10, 10> jacobian;  ///< DP(x*) in scaled coordinates
  std::vector<std::complex<double>> multipliers;
  double spectral_radius = 0;
  double max_abs_torque = 0;     ///< over the fixed-point step [N·m]
  double min_normal_force = 0;   ///< over the fixed-point step [N]
  bool phase_monotonic = false;  ///< θ strictly increasing over the step (samples)
  /// Scaled distance to x* after perturbation_steps from (1 ± perturbation) q̇*.
  double perturbed_distance_plus = 0, perturbed_distance_minus = 0;
  bool perturbations_converged = false;
};

/// One or two steps (two when the prosthetic shank differs from the intact tibia, so the
/// period is two steps) from post-impact state x; fails if the model falls.
Result<biped::SimulationResult> SimulatePeriod(const biped::BipedModel& model, const Gait& gait,
                                               const biped::BipedState& x, int steps,
                                               const AnalysisSettings& settings);

/// Runs every check. Fails (with the reason) if no fixed point is found or the model falls.
Result<GaitAnalysis> AnalyzeGait(const biped::BipedModel& model, const Gait& gait,
                                 const AnalysisSettings& settings);

}  // namespace triprtd::gait
