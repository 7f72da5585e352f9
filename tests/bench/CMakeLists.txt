triprtd_cc_benchmark(NAME biped_bench SRCS biped_bench.cc DEPS triprtd::biped)
target_include_directories(biped_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests
  ${PROJECT_SOURCE_DIR}/libs/biped/src)
triprtd_cc_benchmark(NAME reach_bench SRCS reach_bench.cc ../support/allocation_counter.cc DEPS triprtd::reach)
target_include_directories(reach_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
triprtd_cc_benchmark(NAME planner_bench SRCS planner_bench.cc ../support/allocation_counter.cc DEPS triprtd::planner triprtd::stumble triprtd::targetset)
target_include_directories(planner_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
triprtd_cc_benchmark(NAME mcap_bench SRCS mcap_bench.cc DEPS triprtd::mcap)
