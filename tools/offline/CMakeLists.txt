triprtd_cc_binary(NAME triprtd_offline
  SRCS gait_stage.cc main.cc offline_config.cc stumble_stages.cc stage_support.cc reach_stage.cc
  DEPS triprtd::gait triprtd::stumble triprtd::targetset triprtd::reach triprtd::bundle triprtd_simulate_support CLI11::CLI11 spdlog::spdlog)
target_compile_definitions(triprtd_offline PRIVATE
  TRIPRTD_PLOT_DIR="${PROJECT_SOURCE_DIR}/tools/plot")
