find_package(nlohmann_json 3 REQUIRED)

triprtd_cc_binary(NAME triprtd_simulate
  SRCS
    main.cc
    plot.cc
    simulate_config.cc
    trajectory_writer.cc
  DEPS triprtd::biped triprtd::common CLI11::CLI11 yaml-cpp spdlog::spdlog
       nlohmann_json::nlohmann_json)
# The gnuplot scripts are read from the source tree; --plot-dir overrides this.
target_compile_definitions(triprtd_simulate PRIVATE
  TRIPRTD_PLOT_DIR="${PROJECT_SOURCE_DIR}/tools/plot")
