# The replay CLI (tools/replay) on the committed recording tests/fixtures/replay_stumble.mcap:
# info, compare, corrupt inputs and play on a test-unique DDS domain (no readers needed).
add_test(NAME tools.replay.cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/replay_cli_test.sh $<TARGET_FILE:triprtd_replay>
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(tools.replay.cli PROPERTIES TIMEOUT 60 LABELS replay)
# play --wait-for-readers 1 holds back its first message until a late-joining reader matched.
add_test(NAME tools.replay.late_reader
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/replay_late_reader_test.sh $<TARGET_FILE:triprtd_replay>
          $<TARGET_FILE:triprtd_recorder>
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(tools.replay.late_reader PROPERTIES TIMEOUT 120 LABELS replay)
# The Foxglove layout (deploy/foxglove/triprtd.json) names the fixture's channels and their fields.
add_test(NAME tools.foxglove_layout
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/foxglove_layout_test.sh ${CMAKE_BINARY_DIR}
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(tools.foxglove_layout PROPERTIES TIMEOUT 60 LABELS replay)

triprtd_cc_test(NAME tools_replay_record_report_test
  SRCS record_report_test.cc
  DEPS triprtd_record_report)
