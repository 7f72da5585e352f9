triprtd_cc_test(NAME reach_test
  SRCS poly_zonotope_test.cc heel_strike_set_test.cc
  DEPS triprtd::reach triprtd::targetset)
target_include_directories(reach_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
