add_test(NAME tools.simulate_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/simulate/simulate_cli_test.sh $<TARGET_FILE:triprtd_simulate>
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(tools.simulate_cli PROPERTIES TIMEOUT 300)

add_test(NAME tools.offline_gaits
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/offline/offline_gaits_test.sh $<TARGET_FILE:triprtd_offline>
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(tools.offline_gaits PROPERTIES TIMEOUT 600)
add_test(NAME tools.offline_stumbles
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/offline/offline_stumbles_test.sh $<TARGET_FILE:triprtd_offline>
          $<TARGET_FILE:triprtd_experiment_cli>
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(tools.offline_stumbles PROPERTIES TIMEOUT 600)
add_subdirectory(experiment)
add_subdirectory(launch)
add_subdirectory(replay)
add_subdirectory(bench)
