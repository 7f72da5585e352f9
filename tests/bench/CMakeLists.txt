triprtd_cc_benchmark(NAME biped_bench SRCS biped_bench.cc DEPS triprtd::biped)
target_include_directories(biped_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests
  ${PROJECT_SOURCE_DIR}/libs/biped/src)
triprtd_cc_benchmark(NAME reach_bench SRCS reach_bench.cc DEPS triprtd::reach)
target_include_directories(reach_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
