# Target helpers in the spirit of Abseil's absl_cc_library: one call creates a library
# target with its triprtd:: alias, public include directory, warnings and install rules.
include_guard(GLOBAL)
include(GNUInstallDirs)

# Warnings every project target gets; -Werror only when TRIPRTD_WERROR is on (CI).
function(triprtd_apply_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
  if(TRIPRTD_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# triprtd_cc_library(NAME <lib> SRCS ... [DEPS ...] [PRIVATE_DEPS ...])
# Creates triprtd_<lib> with alias triprtd::<lib>; public headers in libs/<lib>/include.
function(triprtd_cc_library)
  cmake_parse_arguments(ARG "" "NAME" "SRCS;DEPS;PRIVATE_DEPS" ${ARGN})
  set(target triprtd_${ARG_NAME})
  add_library(${target} ${ARG_SRCS})
  add_library(triprtd::${ARG_NAME} ALIAS ${target})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(${target} PUBLIC ${ARG_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  triprtd_apply_warnings(${target})
  install(TARGETS ${target} EXPORT triprtdTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

# triprtd_cc_binary(NAME <exe> SRCS ... [DEPS ...])
function(triprtd_cc_binary)
  cmake_parse_arguments(ARG "" "NAME" "SRCS;DEPS" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SRCS})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_DEPS})
  triprtd_apply_warnings(${ARG_NAME})
  install(TARGETS ${ARG_NAME} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

# triprtd_cc_test(NAME <test> SRCS ... [DEPS ...]): a GoogleTest binary registered with ctest,
# one ctest entry per test case so failures are reported individually.
function(triprtd_cc_test)
  cmake_parse_arguments(ARG "" "NAME" "SRCS;DEPS" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SRCS})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  triprtd_apply_warnings(${ARG_NAME})
  gtest_discover_tests(${ARG_NAME}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    PROPERTIES ENVIRONMENT "TRIPRTD_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
    DISCOVERY_TIMEOUT 60)
endfunction()

# triprtd_cc_benchmark(NAME <bench> SRCS ... [DEPS ...]): a Google Benchmark program (not a test).
function(triprtd_cc_benchmark)
  cmake_parse_arguments(ARG "" "NAME" "SRCS;DEPS" ${ARGN})
  add_executable(${ARG_NAME} ${ARG_SRCS})
  target_link_libraries(${ARG_NAME} PRIVATE ${ARG_DEPS} benchmark::benchmark benchmark::benchmark_main)
  triprtd_apply_warnings(${ARG_NAME})
endfunction()
