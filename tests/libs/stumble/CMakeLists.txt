triprtd_cc_test(NAME stumble_test
  SRCS trajectory_fit_test.cc toe_catch_test.cc stumble_gait_test.cc obstacle_catch_test.cc
       human_variant_test.cc
  DEPS triprtd::stumble triprtd::targetset)
target_include_directories(stumble_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
