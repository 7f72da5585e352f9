triprtd_cc_test(NAME tracking_test SRCS knee_tracker_test.cc DEPS triprtd::tracking)
target_include_directories(tracking_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
