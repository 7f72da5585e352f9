triprtd_cc_test(NAME planner_test SRCS planner_test.cc DEPS triprtd::planner triprtd::stumble triprtd::targetset)
target_include_directories(planner_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
