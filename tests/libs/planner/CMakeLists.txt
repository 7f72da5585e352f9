triprtd_cc_test(NAME planner_test SRCS planner_test.cc DEPS triprtd::planner triprtd::stumble triprtd::targetset)
# The Ipopt problem's derivatives are checked on its private TNLP (libs/planner/src).
target_include_directories(planner_test PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/libs/planner/src)
target_link_libraries(planner_test PRIVATE PkgConfig::IPOPT)
# Its own executable: the allocation counter interposes malloc for the whole process.
triprtd_cc_test(NAME planner_allocation_test
  SRCS planner_allocation_test.cc ../../support/allocation_counter.cc
  DEPS triprtd::planner triprtd::stumble triprtd::targetset)
target_include_directories(planner_allocation_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
triprtd_cc_test(NAME step_safety_test SRCS step_safety_test.cc
  DEPS triprtd::planner triprtd::stumble triprtd::tracking)
target_include_directories(step_safety_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
