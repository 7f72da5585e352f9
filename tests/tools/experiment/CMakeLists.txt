triprtd_cc_test(NAME tools_experiment_report_test
  SRCS report_test.cc
  DEPS triprtd_experiment_report)
target_include_directories(tools_experiment_report_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/libs/experiment)
