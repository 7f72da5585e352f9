# Physical parameters of the planar 5-link human–prosthesis biped (DESIGN.md §2).
# Select a set by name (e.g. `--param-set human_prosthesis`); no code change needed.
#
# Keys (SI units):
#   gravity               [m/s²]   > 0, default 9.81
#   friction_coefficient  [-]      > 0, Coulomb μ at the feet, default 0.6
#   torso | femur | tibia:
#     mass     [kg]     > 0
#     length   [m]      > 0; femur.length must equal tibia.length (θ = −q_h1 − q_h2 − q_p1/2)
#     com      [m]      in [0, length]: distance of the COM from the proximal joint
#                        (hip for torso and femur, knee for tibia)
#     inertia  [kg·m²]  > 0, about the COM
#   prosthetic_tibia: mass, com, inertia of the prosthetic shank (length = tibia.length);
#     optional, defaults to the intact tibia.
parameter_sets:
  rabbit:
    # RABBIT (Chevallereau et al., IEEE Control Systems Magazine 2003), the paper's model.
    gravity: 9.81
    friction_coefficient: 0.6
    torso: {mass: 12.0, length: 0.625, com: 0.24, inertia: 1.33}
    femur: {mass: 6.8, length: 0.4, com: 0.11, inertia: 0.47}
    tibia: {mass: 3.2, length: 0.4, com: 0.24, inertia: 0.20}

  rabbit_light_prosthesis:
    # RABBIT with a lighter prosthetic shank (carbon pylon + foot).
    gravity: 9.81
    friction_coefficient: 0.6
    torso: {mass: 12.0, length: 0.625, com: 0.24, inertia: 1.33}
    femur: {mass: 6.8, length: 0.4, com: 0.11, inertia: 0.47}
    tibia: {mass: 3.2, length: 0.4, com: 0.24, inertia: 0.20}
    prosthetic_tibia: {mass: 2.0, com: 0.20, inertia: 0.12}

  human:
    # 75 kg, 1.75 m adult from Winter's anthropometric tables (Biomechanics and Motor Control
    # of Human Movement, Table 4.1): HAT 0.678 M, thigh 0.100 M, leg+foot 0.061 M; segment
    # lengths 0.245 H (thigh) and 0.246 H (leg) rounded to a common 0.43 m; radii of gyration
    # about the COM 0.496 (HAT), 0.323 (thigh), 0.416 (leg+foot) of segment length.
    gravity: 9.81
    friction_coefficient: 0.6
    torso: {mass: 50.85, length: 0.80, com: 0.32, inertia: 3.18}
    femur: {mass: 7.5, length: 0.43, com: 0.186, inertia: 0.144}
    tibia: {mass: 4.575, length: 0.43, com: 0.261, inertia: 0.146}

  human_prosthesis:
    # The human set with a transfemoral prosthetic shank and foot (about half the intact mass,
    # COM nearer the knee).
    gravity: 9.81
    friction_coefficient: 0.6
    torso: {mass: 50.85, length: 0.80, com: 0.32, inertia: 3.18}
    femur: {mass: 7.5, length: 0.43, com: 0.186, inertia: 0.144}
    tibia: {mass: 4.575, length: 0.43, com: 0.261, inertia: 0.146}
    prosthetic_tibia: {mass: 2.3, com: 0.22, inertia: 0.06}
