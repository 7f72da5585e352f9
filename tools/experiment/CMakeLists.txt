# The report module: libs/experiment's typed results as report.json and report.md (also the DDS
# driver's, which adds its deployment section).
add_library(triprtd_experiment_report STATIC report.cc robustness_report.cc)
target_include_directories(triprtd_experiment_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(triprtd_experiment_report PUBLIC triprtd::experiment nlohmann_json::nlohmann_json)
triprtd_apply_warnings(triprtd_experiment_report)

# The in-process experiment; the binary is triprtd_experiment (the target name is taken by the
# library triprtd::experiment).
triprtd_cc_binary(NAME triprtd_experiment_cli
  SRCS main.cc report_plots.cc
  DEPS triprtd_offline_support triprtd_experiment_report CLI11::CLI11)
set_target_properties(triprtd_experiment_cli PROPERTIES OUTPUT_NAME triprtd_experiment)
target_compile_definitions(triprtd_experiment_cli PRIVATE TRIPRTD_PLOT_DIR="${PROJECT_SOURCE_DIR}/tools/plot")

triprtd_cc_binary(NAME triprtd_scenarios
  SRCS scenarios.cc
  DEPS triprtd_offline_support triprtd::stumble CLI11::CLI11 nlohmann_json::nlohmann_json)

# The same experiment through the DDS deployment: the simulator service's driver.
triprtd_cc_binary(NAME triprtd_simulator
  SRCS dds_main.cc dds_report.cc
  DEPS triprtd_simulator_service triprtd_experiment_report CLI11::CLI11 spdlog::spdlog)
