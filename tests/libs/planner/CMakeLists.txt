triprtd_cc_test(NAME planner_test SRCS planner_test.cc DEPS triprtd::planner triprtd::stumble triprtd::targetset)
# The Ipopt problem's derivatives are checked on its private TNLP (libs/planner/src).
target_include_directories(planner_test PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/libs/planner/src)
target_link_libraries(planner_test PRIVATE PkgConfig::IPOPT)
