# triprtd_latency_bench: a driver of the deployment (deploy/system/latency_bench.yaml and the
# soak), measuring stumble event -> knee command over DDS.
add_library(triprtd_latency_bench_support STATIC latency_rounds.cc latency_report.cc)
target_include_directories(triprtd_latency_bench_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(triprtd_latency_bench_support PUBLIC triprtd_simulator_service nlohmann_json::nlohmann_json)
triprtd_apply_warnings(triprtd_latency_bench_support)
triprtd_cc_binary(NAME triprtd_latency_bench SRCS latency_main.cc DEPS triprtd_latency_bench_support CLI11::CLI11)
