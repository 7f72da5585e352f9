# What every bundle stage shares: also used by triprtd_experiment.
add_library(triprtd_offline_support STATIC stage_support.cc)
target_include_directories(triprtd_offline_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(triprtd_offline_support
  PUBLIC triprtd::config triprtd::gait triprtd::stumble triprtd::targetset triprtd::bundle
         triprtd_simulate_support)
triprtd_apply_warnings(triprtd_offline_support)

triprtd_cc_binary(NAME triprtd_offline
  SRCS gait_stage.cc main.cc stumble_stages.cc reach_stage.cc severity_study.cc
  DEPS triprtd_offline_support triprtd::reach CLI11::CLI11 spdlog::spdlog)
target_compile_definitions(triprtd_offline PRIVATE
  TRIPRTD_PLOT_DIR="${PROJECT_SOURCE_DIR}/tools/plot")
