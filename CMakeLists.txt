cmake_minimum_required(VERSION 3.25)
project(triprtd VERSION 0.1.0 LANGUAGES CXX)

# Release unless the caller says otherwise: the simulator and planners are only
# meaningful (and the benchmarks only honest) with optimisation on.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 23)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(TRIPRTD_WERROR "Treat compiler warnings as errors (on in CI)" OFF)
option(TRIPRTD_BUILD_TESTS "Build the unit tests" ON)
option(TRIPRTD_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(TriprtdTargets)
include(TriprtdSanitizers)  # TRIPRTD_SANITIZE, TRIPRTD_FUZZ (off by default)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)          # header-only: odeint, math root finding
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(OpenSSL REQUIRED)           # libcrypto: bundle checksums
find_package(CGAL 5.5 REQUIRED)          # target-set hulls; only libs/targetset/src/convex_hull.cc
find_package(PkgConfig REQUIRED)
# Ipopt 3.11.9 (MUMPS); only the NLP-solving targets link it.
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
# sd_notify: a service tells the launcher (or systemd) it is ready (services/common/readiness.cc)
pkg_check_modules(SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
# Fast DDS 2.9 and Fast CDR 1.0; only idl/, libs/transport, services and their tests link them.
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)

add_subdirectory(idl)   # DDS wire types (generated at build time), before their users
add_subdirectory(libs)
add_subdirectory(tools)
add_subdirectory(services)  # the DDS services

# What the main job runs (tools/main_job.sh builds only this, so a fresh clone gets to the
# report without compiling the tests, benchmarks and fuzzers first).
add_custom_target(triprtd_main_job DEPENDS
  triprtd_offline triprtd_experiment_cli triprtd_scenarios triprtd_simulator triprtd_simulate
  triprtd_launch triprtd_planner_worker triprtd_arbiter triprtd_human_prediction
  triprtd_knee_tracker triprtd_recorder)
# What the benchmark command (tools/bench/benchmarks.sh) runs besides: the latency driver, the
# replay, the Foxglove bridge.
add_custom_target(triprtd_benchmarks DEPENDS
  triprtd_main_job triprtd_latency_bench triprtd_replay triprtd_foxglove_bridge)

if(TRIPRTD_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()
if(TRIPRTD_FUZZ)
  add_subdirectory(tests/fuzz)  # libFuzzer targets (clang), built by tools/fuzz.sh
endif()
