# What every service shares (options, participant from the XML profiles, Health, signals,
# the bundle); the services link it and stay thin.
add_library(triprtd_service_support STATIC service_support.cc readiness.cc round_inputs.cc)
target_include_directories(triprtd_service_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(triprtd_service_support
  PUBLIC triprtd::transport triprtd::online triprtd::tracking triprtd::config triprtd::bundle CLI11::CLI11 spdlog::spdlog
  PRIVATE PkgConfig::SYSTEMD)
triprtd_apply_warnings(triprtd_service_support)
