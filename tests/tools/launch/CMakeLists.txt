# The deployment launcher (tools/launch) and the network-namespace scripts (deploy/netns).
# Each case is its own ctest entry (own process, own DDS domain, own namespaces), so they run
# in parallel and a failure names the case.
add_executable(netns_ping netns_ping.cc)
target_link_libraries(netns_ping PRIVATE triprtd::transport CLI11::CLI11)
triprtd_apply_warnings(netns_ping)

add_executable(ready_standin ready_standin.cc)
target_link_libraries(ready_standin PRIVATE PkgConfig::SYSTEMD)
triprtd_apply_warnings(ready_standin)

foreach(case validate driver crash keep sigkill signal orphans shm overlay respawn storm never)
  add_test(NAME tools.launch.${case}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/launch_test.sh $<TARGET_FILE:triprtd_launch>
            $<TARGET_FILE:netns_ping> ${case} $<TARGET_FILE:ready_standin>
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(tools.launch.${case} PROPERTIES TIMEOUT 60 LABELS launch)
endforeach()

# Need root (CAP_SYS_ADMIN, CAP_NET_ADMIN) for `ip netns add`; where that fails the script
# prints the exact error and exits 77: SKIPPED, not passed.
foreach(case ping launch)
  add_test(NAME tools.launch.netns_${case}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/netns_test.sh $<TARGET_FILE:triprtd_launch>
            $<TARGET_FILE:netns_ping> ${case}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(tools.launch.netns_${case} PROPERTIES TIMEOUT 60 SKIP_RETURN_CODE 77 LABELS "launch;netns")
endforeach()
