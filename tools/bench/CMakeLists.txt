# triprtd_latency_bench: a driver of the deployment (deploy/system/latency_bench.yaml and the
# soak), measuring stumble event -> knee command over DDS.
add_library(triprtd_latency_bench_support STATIC latency_rounds.cc latency_report.cc)
target_include_directories(triprtd_latency_bench_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(triprtd_latency_bench_support PUBLIC triprtd_simulator_service nlohmann_json::nlohmann_json)
triprtd_apply_warnings(triprtd_latency_bench_support)
triprtd_cc_binary(NAME triprtd_latency_bench SRCS latency_main.cc DEPS triprtd_latency_bench_support CLI11::CLI11)

# The outage study's table (tools/bench/outage.sh runs the kills): pure JSON in, figures out.
add_library(triprtd_outage_analysis STATIC outage_report.cc)
target_include_directories(triprtd_outage_analysis PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(triprtd_outage_analysis PUBLIC triprtd::common nlohmann_json::nlohmann_json)
triprtd_apply_warnings(triprtd_outage_analysis)
triprtd_cc_binary(NAME triprtd_outage_report SRCS outage_main.cc DEPS triprtd_outage_analysis CLI11::CLI11)
