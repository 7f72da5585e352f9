add_subdirectory(idl)
add_subdirectory(libs)
add_subdirectory(tools)
add_subdirectory(services)
add_subdirectory(system)
add_subdirectory(lint)
if(TRIPRTD_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()

# Fuzz smoke (issue 9): configures and builds the libFuzzer tree (clang 16, ASan+UBSan) in
# fuzz/ under this build directory and runs every fuzz target on a few thousand inputs
# (tools/fuzz.sh --smoke). Skipped (77) when clang-16 is not installed; alone, because the
# build takes both cores.
add_test(NAME fuzz.smoke
  COMMAND bash ${PROJECT_SOURCE_DIR}/tools/fuzz.sh --smoke --no-install --build-dir ${CMAKE_BINARY_DIR}/fuzz
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(fuzz.smoke PROPERTIES LABELS fuzz SKIP_RETURN_CODE 77 TIMEOUT 3600 RUN_SERIAL TRUE)
