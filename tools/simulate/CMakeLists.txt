# Config loading, CSV/JSON writers and gnuplot pictures of a walk: shared by triprtd_simulate
# and the offline stages (tools only; never linked into libs/).
add_library(triprtd_simulate_support STATIC plot.cc simulate_config.cc trajectory_writer.cc)
target_include_directories(triprtd_simulate_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(triprtd_simulate_support
  PUBLIC triprtd::biped triprtd::common triprtd::config
  PRIVATE spdlog::spdlog nlohmann_json::nlohmann_json)
triprtd_apply_warnings(triprtd_simulate_support)

triprtd_cc_binary(NAME triprtd_simulate
  SRCS main.cc
  DEPS triprtd_simulate_support CLI11::CLI11 spdlog::spdlog)
# The gnuplot scripts are read from the source tree; --plot-dir overrides this.
target_compile_definitions(triprtd_simulate PRIVATE
  TRIPRTD_PLOT_DIR="${PROJECT_SOURCE_DIR}/tools/plot")
