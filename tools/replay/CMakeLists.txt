# Replay: the recording side (MCAP, no DDS; tests link it) and the CLI.
add_library(triprtd_recorded_messages STATIC recorded_messages.cc)
target_include_directories(triprtd_recorded_messages PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(triprtd_recorded_messages PUBLIC triprtd::mcap triprtd::common)
triprtd_apply_warnings(triprtd_recorded_messages)
triprtd_cc_binary(NAME triprtd_replay SRCS main.cc
  DEPS triprtd_recorded_messages triprtd::transport CLI11::CLI11 nlohmann_json::nlohmann_json)
