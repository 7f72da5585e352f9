# triprtd_launch: starts the whole online system from one YAML file (README.md). It starts
# processes and never links DDS: the services own their participants.
triprtd_cc_binary(NAME triprtd_launch
  SRCS main.cc system_config.cc supervisor.cc shm_cleanup.cc status_report.cc ready_notify.cc
  DEPS triprtd::common triprtd::config CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(triprtd_launch PRIVATE
  TRIPRTD_BUILD_DIR="${PROJECT_BINARY_DIR}"
  TRIPRTD_DEFAULT_DDS_PROFILES="${PROJECT_SOURCE_DIR}/deploy/dds/profiles.xml")
