# triprtd_simulate demo: RABBIT walking on flat ground under the joint PD controller.
#
#   build/tools/simulate/triprtd_simulate --config deploy/config/simulate_demo.yaml --out out/simulate
#
# It starts from the textbook RABBIT impact configuration with the whole body rotating
# forward about the stance foot, applies the impact map, and walks 10 steps; the step
# length settles at about 0.44 m and the step time at about 0.59 s.
#
# Units are SI unless a key or value says otherwise. Unknown keys are errors.
# Relative paths are tried against the working directory, then against this file's folder.

model:
  params_file: deploy/config/biped_params.yaml   # parameter file (string)
  parameter_set: rabbit         # set name inside params_file (string); --param-set overrides
  prosthesis_in_stance: true    # [bool] the prosthesis is on the stance leg of initial_state
                                # (with apply_impact the legs swap, so step 0 is intact-stance)

initial_state:
  convention: textbook_deg      # how q is written: textbook_deg or triprtd_rad
  # textbook_deg: Westervelt/Grizzle order (stance hip, swing hip, stance knee, swing knee,
  #   torso) [deg], hips measured from the torso axis (~180 deg standing);
  # triprtd_rad: our order (q_h1 torso, q_h2 stance hip, q_h3 swing hip, q_h4 swing knee,
  #   q_p1 stance knee) [rad].
  # This is the book's RABBIT impact configuration: both feet on the ground, swing foot
  # 0.44 m ahead.
  q: [183.5, 215.3, -20.1, -19.0, -9.5]
  # Velocity, always in OUR order (q_h1, q_h2, q_h3, q_h4, q_p1) [rad/s]. Torso rate
  # -1.2 rad/s with zero relative rates: the rigid body rotates forward about the stance foot.
  qd: [-1.2, 0.0, 0.0, 0.0, 0.0]
  apply_impact: true            # [bool] state is pre-impact: start from ApplyImpact's relabelled
                                # post-impact state (a consistent start for step 0)

# Joint PD with references affine in the phase theta = -q_h1 - q_h2 - q_p1/2 [rad]:
#   r_j = reference_offset_j + reference_slope_j * theta,  u_j = -kp_j e_j - kd_j de_j,
# joints in the order (stance hip q_h2, swing hip q_h3, swing knee q_h4, stance knee q_p1).
# The references were built from "virtual" targets:
#   torso q_h1 = -0.2 rad (leaning forward) and stance knee q_p1 = -0.05 rad: then
#     q_h2 = -theta - q_h1 - q_p1/2 = 0.225 - 1.0 theta keeps the torso fixed;
#   swing knee q_h4 = -0.65 + 1.6 theta: flexed after lift-off, extending towards touchdown;
#   swing-leg angle (hip-to-foot line, forward positive) psi = q_h1 + q_h3 + q_h4/2 =
#     0.03 + 1.0 theta, i.e. the swing leg mirrors the stance leg, slightly ahead:
#     q_h3 = psi - q_h1 - q_h4/2 = 0.555 + 0.2 theta.
controller:
  kp: [350, 350, 350, 350]      # proportional gains [N·m/rad], >= 0
  kd: [50, 50, 50, 50]          # derivative gains [N·m·s/rad], >= 0
  reference_offset: [0.225, 0.555, -0.65, -0.05]   # r_j at theta = 0 [rad]
  reference_slope: [-1.0, 0.2, 1.6, 0.0]           # dr_j/dtheta [rad/rad]
  torque_limit: 100             # symmetric saturation of every joint torque [N·m], > 0

simulation:
  max_steps: 10                 # stop after this many heel strikes, >= 1; --steps overrides
  max_time: 10.0                # simulated time limit [s], > 0; --duration overrides
  rel_tol: 1.0e-7               # integrator relative tolerance [-], > 0 (the library default)
  abs_tol: 1.0e-7               # integrator absolute tolerance [rad, rad/s], > 0 (the library default)
  max_dt: 0.01                  # largest integrator step, bounds the guard bracket [s], > 0
  guard_min_step_time: 0.05     # heel strike ignored this long after each impact [s], >= 0
  sample_interval: 0.005        # trajectory.csv sampling interval [s], > 0
  nominal_step_time: 0.5        # a step longer than 3x this is a fall (step_too_long) [s], > 0
