# In-process tests of the DDS services (each runs the service class on a test-unique domain),
# and the command-line test of their binaries.
set(services_test_includes ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/services ${CMAKE_CURRENT_SOURCE_DIR})

triprtd_cc_test(NAME services_planner_worker_test
  SRCS planner_worker/planner_worker_service_test.cc
  DEPS triprtd_planner_worker_service)
triprtd_cc_test(NAME services_arbiter_test
  SRCS arbiter/arbiter_service_test.cc
  DEPS triprtd_arbiter_service triprtd_planner_worker_service)
triprtd_cc_test(NAME services_human_prediction_test
  SRCS human_prediction/human_prediction_service_test.cc
  DEPS triprtd_human_prediction_service)
foreach(t services_planner_worker_test services_arbiter_test services_human_prediction_test)
  target_include_directories(${t} PRIVATE ${services_test_includes})
  target_compile_definitions(${t} PRIVATE TRIPRTD_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endforeach()

add_test(NAME services.cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/services_cli_test.sh
          $<TARGET_FILE:triprtd_planner_worker> $<TARGET_FILE:triprtd_arbiter> $<TARGET_FILE:triprtd_human_prediction>
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(services.cli PROPERTIES TIMEOUT 60)
