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
  # Toe catch (DESIGN.md §3, paper Sec. III-B): the prosthesis is in stance; at onset_phase of
  # the θ-range the swing foot is caught, at the scenario's release_phase the human swings to
  # one of `configurations` final configurations k ∈ [0, 1] (step length
  # L·(1 + base_of_support_range·(2k − 1))). The scenario named by `scenario` is the one the
  # bundle (library, fits, target sets, reachable sets) and the experiment are built on; the
  # stumbles stage also compares all of them on the same gaits (stumbles.md, "Scenarios").
  scenario: obstacle           # a key of `scenarios`
  onset_phase: 0.6             # s [-]
  swing_gains: [1500, 60]      # swing hip/knee PD [N·m/rad, N·m·s/rad]
  knee_gains: [1500, 60]       # prosthetic stance knee on its velocity plan
  torque_limit: 100.0          # every joint [N·m]
  configurations: 10           # final configurations per step length, >= 2
  knee_search:                 # the grid of (v_during, v_after) searched per configuration
    velocity_min: -4.0         # [rad/s]
    velocity_max: 4.0          # [rad/s]
    grid: 17                   # cells per axis
  steps_after: 10              # nominal steps walked after the stumble step
  convergence_tolerance: 0.02  # recovered: max(|q − q*| [rad], 0.1·|q̇ − q̇*| [rad/s]) below this
  # Every scenario sets: catch (obstacle | torque_hold); release_phase (s, after onset_phase);
  # knee_lift (extra mid-swing knee flexion [rad]); and, each either one number or
  # {shortest, longest} (linear in step length in between, as the paper interpolated its
  # hand-picked recoveries): base_of_support_range (half-range of the final step length [-],
  # [0, 0.49]); recovery_time_fraction (swing to the final configuration, × the gait's step
  # time [-]); hold_torque_limit (the swing hip/knee bound while caught [N·m]: the human's
  # strength with an obstacle, the hold itself without); retraction_rate (swing-hip backward
  # rate at landing [rad/s]); torso_gains: {kp [N·m/rad], kd [N·m·s/rad]} (stance-hip torso
  # righting);
  # knee_ramp_time (the knee plan's rate changes ramp over this [s], optional, default 0);
  # friction_utilisation (the fraction of μ a library recovery may use at the stance foot,
  # (0, 1]); strict_contact (optional, default true: unilateral stance contact, friction
  # cone, admissible impulses); fit_heel_strike_weight (optional, default 0: how much the
  # eq. (9) fits weigh each trial's heel-strike state, × the samples of its second piece,
  # >= 0); and, with catch: obstacle, obstacle: {height_above_toe: the
  # face's top above the toe at onset [m], (0, 1); lift_clearance: the toe lifted this far
  # above the top before the swing [m]; lift_time_fraction: the lift's duration × the step
  # time [-], (0, 1]; both may be {shortest, longest}}.
  scenarios:
    # The obstacle is part of the model (biped/toe_obstacle.h): a vertical face at the toe at
    # onset stops it with a plastic impulse and a one-sided force; the human keeps swinging
    # (bounded by its strength) until release, then lifts the toe over the face and swings.
    # Measured on the 0.44 m gait (knee plans on a 7×7 grid over ±2 rad/s, k = 0, 0.5, 1):
    # with the catch to s = 0.8 and any strength from 5 to 60 N·m no plan recovered (the
    # stance foot slips in the swing over, or the trunk falls forward: 60 N·m stops θ̇ within
    # 60 ms); to s = 0.65 recoveries exist. The human's recovery below (release 0.65, strength
    # 20 N·m, the ends at 0.30 and 0.55 m) was found by random search at both ends; the knee
    # plan's rate steps are ramped (knee_ramp_time): stepped, 14 of 49 plans slipped at the
    # catch itself. Library: 100 / 100 recover at the full μ (at 0.9 μ: 98), nominal knee
    # 0 / 100.
    obstacle:
      catch: obstacle
      release_phase: 0.65
      base_of_support_range: {shortest: 0.055, longest: 0.02}
      recovery_time_fraction: {shortest: 0.215, longest: 0.208}
      knee_lift: 0.0
      hold_torque_limit: 20.0
      retraction_rate: {shortest: 1.22, longest: 0.65}
      torso_gains: {kp: {shortest: 121, longest: 100}, kd: {shortest: 15.2, longest: 10.9}}
      knee_ramp_time: 0.03
      friction_utilisation: 1.0
      fit_heel_strike_weight: 1.0  # unweighted, the fits missed the heel-strike velocities by
                                   # up to 1.5 rad/s and no fitted heel strike walked on
      obstacle:
        height_above_toe: 0.03
        lift_clearance: {shortest: 0.018, longest: 0.023}
        lift_time_fraction: {shortest: 0.093, longest: 0.07}
    # The catch the project used until 2026-12-21: no obstacle; a torque-limited hold slows
    # the caught foot but does not pin it (at 0.44 m, 5.6 N·m, it still moves 15 of the 19 cm
    # it would move uncaught). Holds of 15 N·m and more left no recovering plan.
    weak_hold:
      catch: torque_hold
      release_phase: 0.8
      base_of_support_range: 0.05
      recovery_time_fraction: 0.15
      knee_lift: 0.0           # measured: 0.3 makes the stance foot slip in every trial
      hold_torque_limit: {shortest: 10.0, longest: 2.0}
      retraction_rate: {shortest: 1.0, longest: 0.0}
      torso_gains: {kp: 0, kd: 0}  # the torso is left free (trunk flexion): righting it
                                   # pushed the stance foot past friction
      friction_utilisation: 0.9  # at 1.0 the recoveries touch the friction cone at release
    # A diagnostic of the authors' simulator: an internal 100 N·m pin of the caught foot, the
    # stance foot held bilaterally, no friction or impulse-sign checks. Not a result.
    paper_physics:
      catch: torque_hold
      release_phase: 0.8
      base_of_support_range: 0.05
      recovery_time_fraction: 0.15
      knee_lift: 0.0
      hold_torque_limit: 100.0
      retraction_rate: {shortest: 1.0, longest: 0.0}
      torso_gains: {kp: 0, kd: 0}
      friction_utilisation: 1.0
      strict_contact: false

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
