# The deployment end to end (DESIGN.md §5): a small bundle once (FIXTURES_SETUP), then the whole
# stack under the launcher on loopback and across two network namespaces. The two runs share
# the CPUs heavily, so they take turns (RESOURCE_LOCK).
set(system_bundle ${CMAKE_CURRENT_BINARY_DIR}/small_bundle)
add_test(NAME system.bundle
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/small_bundle.sh $<TARGET_FILE:triprtd_offline> ${system_bundle})
set_tests_properties(system.bundle PROPERTIES FIXTURES_SETUP system_bundle TIMEOUT 300 LABELS system)
foreach(case loopback netns)
  add_test(NAME system.${case}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/system_test.sh $<TARGET_FILE:triprtd_launch> ${system_bundle} ${case}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(system.${case} PROPERTIES FIXTURES_REQUIRED system_bundle RESOURCE_LOCK system_cpu
    TIMEOUT 240 SKIP_RETURN_CODE 77 LABELS system)
endforeach()
