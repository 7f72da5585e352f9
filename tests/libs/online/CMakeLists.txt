triprtd_cc_test(NAME online_test
  SRCS planning_context_test.cc worker_core_test.cc arbiter_core_test.cc predictor_test.cc round_joiner_test.cc worker_group_test.cc
       knee_tracker_core_test.cc
  DEPS triprtd::online triprtd::bundle triprtd::config)
target_include_directories(online_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
