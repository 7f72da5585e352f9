#pragma once
/// Settings of the periodic-gait optimisation (one gait per step length).

#include <vector>

namespace triprtd::gait {

struct GaitDesign {
  double step_length = 0.4;           ///< swing-foot x at heel strike [m]
  double torque_limit = 100.0;        ///< |u_j| bound at every grid node [N·m]
  double friction_coefficient = 0.6;  ///< μ for stance GRF and impact impulse [-]
  /// The gait uses at most this fraction of μ, so perturbed steps do not slip [-].
  double friction_margin = 0.8;
  double min_normal_force = 20.0;  ///< stance GRF normal lower bound [N]
  double clearance = 0.04;         ///< swing-foot height ≥ clearance · 4 s (1 − s) [m]
  double min_phase_rate = 0.3;     ///< θ̇ lower bound along the step [rad/s]
  double max_zero_dynamics_multiplier = 0.9;  ///< stability margin of the zero dynamics [-]
  int grid_intervals = 30;              ///< phase grid for constraints, cost and the ζ ODE (RK4)
  double ipopt_tol = 1e-6;              ///< Ipopt tol (scaled optimality; feasibility has its own)
  double ipopt_constr_viol_tol = 1e-8;  ///< Ipopt constr_viol_tol [constraint units]
  int ipopt_max_iter = 3000;
  double ipopt_max_cpu_time = 120.0;  ///< [s] (Ipopt 3.11 has no max_wall_time)
  int ipopt_print_level = 0;
  double cost_scale = 1e-2;  ///< Ipopt obj_scaling_factor [1/(N²·m·s)]

  /// Throws ContractViolation naming the bad field.
  void Validate() const;
};

/// The step lengths of the default library: n values evenly from lo to hi [m].
std::vector<double> StepLengths(double lo = 0.30, double hi = 0.55, int n = 10);

}  // namespace triprtd::gait
