# The binary is triprtd_experiment (the target name is taken by the library triprtd::experiment).
triprtd_cc_binary(NAME triprtd_experiment_cli
  SRCS main.cc report_plots.cc
  DEPS triprtd_offline_support triprtd::experiment CLI11::CLI11)
set_target_properties(triprtd_experiment_cli PROPERTIES OUTPUT_NAME triprtd_experiment)
target_compile_definitions(triprtd_experiment_cli PRIVATE TRIPRTD_PLOT_DIR="${PROJECT_SOURCE_DIR}/tools/plot")

triprtd_cc_binary(NAME triprtd_scenarios
  SRCS scenarios.cc
  DEPS triprtd_offline_support triprtd::stumble CLI11::CLI11 nlohmann_json::nlohmann_json)
