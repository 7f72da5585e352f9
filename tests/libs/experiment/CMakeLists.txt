triprtd_cc_test(NAME experiment_test
  SRCS summary_test.cc landing_test.cc robustness_test.cc
  DEPS triprtd::experiment)
target_include_directories(experiment_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
