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

stumbles:
  # Toe catch (DESIGN.md §3, paper Sec. III-B): the prosthesis is in stance; from onset_phase to
  # release_phase of the θ-range the swing foot is held in place by a torque-limited hold of
  # the swing hip and knee, then the human swings to one of `configurations` final
  # configurations k ∈ [0, 1] (step length L·(1 + base_of_support_range·(2k − 1))).
  onset_phase: 0.6             # s [-]
  release_phase: 0.8           # s [-]
  base_of_support_range: 0.05  # half-range of the final step length [-], [0, 0.49]
  recovery_time_fraction: 0.15 # swing duration after release, × the gait's step time [-]
  knee_lift: 0.0               # extra mid-swing knee flexion [rad]; measured: 0.3 makes the
                               # stance foot slip in every trial
  # Trip severity and leg retraction, linear in step length between the shortest and the
  # longest gait. These holds slow the caught foot but do not pin it: at 0.44 m (5.6 N·m) it
  # still moves 15 cm of the 19 cm it would move uncaught. Measured at 0.44 m, k = 0.5, over
  # the 289-plan knee grid: holds of 15 N·m and more (drift ≤ 10 cm; 50 N·m: 4 cm) leave no
  # recovering plan for any tried recovery timing, retraction, knee lift, torso gains, or μ up
  # to 5; with a 10 N·m hold no plan recovers a 0.55 m step. See the stumble issue's note.
  hold_torque_limit: {shortest: 10.0, longest: 2.0}   # [N·m], > 0
  retraction_rate: {shortest: 1.0, longest: 0.0}      # swing-hip backward rate at landing [rad/s]
  swing_gains: [1500, 60]      # swing hip/knee PD [N·m/rad, N·m·s/rad]
  torso_gains: [0, 0]          # stance-hip torso righting; 0: the torso is left free (trunk
                               # flexion), righting it pushes the stance foot past friction
  knee_gains: [1500, 60]       # prosthetic stance knee on its velocity plan
  torque_limit: 100.0          # every joint [N·m]
  configurations: 10           # final configurations per step length, >= 2
  knee_search:                 # the grid of (v_during, v_after) searched per configuration
    velocity_min: -4.0         # [rad/s]
    velocity_max: 4.0          # [rad/s]
    grid: 17                   # cells per axis
  steps_after: 10              # nominal steps walked after the stumble step
  convergence_tolerance: 0.02  # recovered: max(|q − q*| [rad], 0.1·|q̇ − q̇*| [rad/s]) below this
  friction_utilisation: 0.9    # a library recovery may use this fraction of μ at the stance
                               # foot, (0, 1]. Measured: at 1.0 the recoveries touch the friction
                               # cone at release, and 30 of 264 planned trials of a prototype
                               # experiment slipped there; at 0.9 all 100 still recover

targetsets:
  grid: 29                     # (k_h, k_p) samples per axis, >= 2 (spacing 0.05 with the extension)
  k_extension: 0.2             # the grid spans [-0.2, 1.2]^2, extrapolating the fits: without it
                               # the edge K_h's reach lies on X_T's boundary and is never feasible
                               # (the paper's Sec. V); beyond [0, 1] samples are walk-on trials only
  steps_after: 10              # nominal steps walked from each fitted heel strike
  convergence_tolerance: 0.02  # as for the stumbles
  shrink_margin: 1.0e-6        # failures end at least this far outside X_T
  knee_tick: 1.0e-3            # [s] the planned knee is tracked by a sampled-data PD at 1 kHz, as
                               # an embedded tracker (and the DDS knee_tracker) does; 0 = continuous
  check_stumble_step: true     # a sample succeeds only if its stumble step (the library's human
                               # toward k_h, the knee tracking q̃_p(τ; k_p)) also recovers, at the
                               # full μ; measured without it: 5 of 85 plans slipped mid-step
