# Offline pipeline configuration (triprtd_offline). Units are SI unless a key says otherwise;
# unknown keys are errors. Relative paths are tried against the working directory, then
# against this file's folder.

model:
  params_file: deploy/config/biped_params.yaml  # parameter file (string)
  parameter_set: rabbit        # set name (string); gaits assume identical legs unless the
                               # prosthetic shank differs, in which case checks use 2-step periods

gaits:
  # The first solve is seeded by a Bézier fit of the last step of this PD-walking simulation;
  # every other step length is warm-started from its neighbour (continuation).
  seed_simulation: deploy/config/simulate_demo.yaml
  step_lengths: {min: 0.30, max: 0.55, count: 10}   # [m], count >= 1
  torque_limit: 100.0          # |u_j| bound along the gait [N·m], > 0
  friction_coefficient: 0.6    # μ [-], > 0
  friction_margin: 0.8         # the gait uses at most this fraction of μ [-], (0, 1]
  min_normal_force: 20.0       # stance GRF normal lower bound [N]
  clearance: 0.04              # swing-foot height >= clearance·4s(1−s) [m]
  min_phase_rate: 0.3          # θ̇ lower bound [rad/s], > 0
  max_zero_dynamics_multiplier: 0.9   # zero-dynamics stability margin [-], (0, 1)
  grid_intervals: 30           # constraint/cost grid over the step, [4, 400]
  ipopt:
    tol: 1.0e-6                # scaled optimality tolerance
    constr_viol_tol: 1.0e-8    # absolute constraint tolerance
    max_iter: 3000
    max_cpu_time: 120.0        # [s] per gait (Ipopt 3.11 has no wall-time limit)
  controller:                  # nominal phase-based controller: u = u_ff − Kp e − Kd ė
    kp: [1500, 1500, 1500, 1500]   # [N·m/rad], >= 0 (stance hip, swing hip, swing knee, stance knee)
    kd: [60, 60, 60, 60]           # [N·m·s/rad], >= 0
  checks:
    perturbation: 0.05         # relative velocity perturbation of the fixed point [-]
    perturbation_steps: 50     # steps walked from each perturbed start
    convergence_tolerance: 1.0e-3   # scaled distance to the fixed point after those steps
