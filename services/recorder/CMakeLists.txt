# The recorder: Recording (MCAP side, no DDS), the service class (tests link both) and the binary.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE triprtd_git_commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT triprtd_git_commit)
  set(triprtd_git_commit "unknown")
endif()

add_library(triprtd_recording STATIC recording.cc)
target_include_directories(triprtd_recording PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(triprtd_recording PUBLIC triprtd::mcap triprtd::idl triprtd::common)
triprtd_apply_warnings(triprtd_recording)

add_library(triprtd_recorder_service STATIC recorder_service.cc)
target_include_directories(triprtd_recorder_service PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(triprtd_recorder_service PUBLIC triprtd_recording triprtd_service_support)
triprtd_apply_warnings(triprtd_recorder_service)

triprtd_cc_binary(NAME triprtd_recorder SRCS main.cc DEPS triprtd_recorder_service triprtd::bundle nlohmann_json::nlohmann_json)
# Recorded in every file's metadata (configure-time commit: rerun cmake after a commit to refresh).
target_compile_definitions(triprtd_recorder PRIVATE TRIPRTD_VERSION="${PROJECT_VERSION}"
                           TRIPRTD_GIT_COMMIT="${triprtd_git_commit}")
