# Replay: the recording side (MCAP, no DDS; tests link it) and the CLI.
add_library(triprtd_recorded_messages STATIC recorded_messages.cc)
target_include_directories(triprtd_recorded_messages PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(triprtd_recorded_messages PUBLIC triprtd::mcap triprtd::common)
triprtd_apply_warnings(triprtd_recorded_messages)
# The record/replay report's logic (pure; tests link it).
add_library(triprtd_record_report STATIC record_report.cc)
target_include_directories(triprtd_record_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(triprtd_record_report PUBLIC triprtd_recorded_messages nlohmann_json::nlohmann_json)
triprtd_apply_warnings(triprtd_record_report)
triprtd_cc_binary(NAME triprtd_replay SRCS main.cc report_command.cc
  DEPS triprtd_record_report triprtd_recorded_messages triprtd::transport CLI11::CLI11 nlohmann_json::nlohmann_json)
