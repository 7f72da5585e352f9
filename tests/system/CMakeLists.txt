# The deployment end to end (DESIGN.md §5): a small bundle once (FIXTURES_SETUP), then the whole
# stack under the launcher on loopback and across two network namespaces. The two runs share
# the CPUs heavily, so they take turns (RESOURCE_LOCK).
set(system_bundle ${CMAKE_CURRENT_BINARY_DIR}/small_bundle)
add_test(NAME system.bundle
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/small_bundle.sh $<TARGET_FILE:triprtd_offline> ${system_bundle})
set_tests_properties(system.bundle PROPERTIES FIXTURES_SETUP system_bundle TIMEOUT 300 LABELS system)
foreach(case loopback netns realtime)
  add_test(NAME system.${case}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/system_test.sh $<TARGET_FILE:triprtd_launch> ${system_bundle} ${case}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(system.${case} PROPERTIES FIXTURES_REQUIRED system_bundle RESOURCE_LOCK system_cpu
    TIMEOUT 240 SKIP_RETURN_CODE 77 LABELS system)
endforeach()

# Record and replay (DESIGN.md §6): the recorded fixture tests/fixtures/replay_stumble.mcap
# (tools/replay/make_fixtures.sh) replayed into fresh services, compared with what it recorded;
# a recording of the running system checked against what was sent; replay recorded again.
add_executable(compare_decisions compare_decisions.cc)
target_link_libraries(compare_decisions PRIVATE triprtd::mcap triprtd::idl)
triprtd_apply_warnings(compare_decisions)
foreach(case tracker workers arbiter roundtrip record)
  add_test(NAME replay.${case}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/replay_test.sh ${CMAKE_BINARY_DIR} ${system_bundle} ${case}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(replay.${case} PROPERTIES FIXTURES_REQUIRED system_bundle RESOURCE_LOCK system_cpu
    TIMEOUT 240 LABELS "system;replay")
endforeach()
