# Gates on the source tree itself (label lint; `ctest -L lint`).
add_test(NAME lint.include_graph
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/include_graph_test.sh ${PROJECT_SOURCE_DIR})
add_test(NAME lint.include_graph_self_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/include_graph_test.sh --self-test)
set_tests_properties(lint.include_graph lint.include_graph_self_test PROPERTIES LABELS lint TIMEOUT 120)
add_test(NAME lint.format COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/format_test.sh ${PROJECT_SOURCE_DIR})
add_test(NAME lint.format_self_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/format_test.sh --self-test)
set_tests_properties(lint.format lint.format_self_test PROPERTIES LABELS lint TIMEOUT 300 SKIP_RETURN_CODE 77)
# clang-tidy 16 on every translation unit of libs/ and services/ (~8 min on 2 cores): it takes
# both cores, so ctest -j 2 runs nothing beside it (timing-sensitive system tests stay calm).
add_test(NAME lint.tidy COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tidy_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(lint.tidy PROPERTIES LABELS lint TIMEOUT 1800 SKIP_RETURN_CODE 77 PROCESSORS 2
  ENVIRONMENT "JOBS=2")
add_test(NAME lint.held_out COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/held_out_test.sh ${PROJECT_SOURCE_DIR})
add_test(NAME lint.held_out_self_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/held_out_test.sh --self-test)
set_tests_properties(lint.held_out lint.held_out_self_test PROPERTIES LABELS lint TIMEOUT 60)
