triprtd_cc_test(NAME biped_test
  SRCS
    hybrid_simulator_test.cc
    impact_test.cc
    joint_pd_controller_test.cc
    model_scalar_test.cc
    model_test.cc
    params_test.cc
    phase_test.cc
    spd_solve_test.cc
    toe_obstacle_test.cc
  DEPS triprtd::biped)
# spd_solve_test exercises a private header of libs/biped.
target_include_directories(biped_test PRIVATE ${PROJECT_SOURCE_DIR}/tests
  ${PROJECT_SOURCE_DIR}/libs/biped/src)
