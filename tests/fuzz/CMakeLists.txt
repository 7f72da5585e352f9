# libFuzzer targets (TRIPRTD_FUZZ=ON, clang >= 16; cmake/TriprtdSanitizers.cmake compiles every
# library with -fsanitize=fuzzer-no-link,address,undefined). tools/fuzz.sh builds the
# `triprtd_fuzzers` target and runs each fuzzer on its seed corpus; fuzz_targets.txt (written
# here) lists them: name, binary, -max_len, seed directories.
set(fuzz_seed_dir ${CMAKE_CURRENT_BINARY_DIR}/seeds)
set(fuzz_targets "")
set(fuzz_manifest "")

# triprtd_fuzz_target(NAME <n> SRCS ... DEPS ... MAX_LEN <bytes> SEEDS <dir>... [DEFINES ...])
function(triprtd_fuzz_target)
  cmake_parse_arguments(ARG "" "NAME;MAX_LEN" "SRCS;DEPS;SEEDS;DEFINES;INCLUDES" ${ARGN})
  set(target ${ARG_NAME}_fuzz)
  add_executable(${target} ${ARG_SRCS})
  target_link_libraries(${target} PRIVATE ${ARG_DEPS})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${ARG_INCLUDES})
  target_compile_definitions(${target} PRIVATE TRIPRTD_FUZZ_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ${ARG_DEFINES})
  triprtd_apply_warnings(${target})
  string(JOIN "," seeds ${ARG_SEEDS})
  set(fuzz_targets ${fuzz_targets} ${target} PARENT_SCOPE)
  set(fuzz_manifest "${fuzz_manifest}${ARG_NAME} $<TARGET_FILE:${target}> ${ARG_MAX_LEN} ${seeds}\n" PARENT_SCOPE)
endfunction()

triprtd_fuzz_target(NAME mcap_reader SRCS mcap_reader_fuzz.cc DEPS triprtd::mcap
  MAX_LEN 65536 SEEDS ${fuzz_seed_dir}/mcap_reader)
# The lz4 chunk path alone (any records, any declared size; the round trip as oracle), and the
# summary merge (a summary with any subset of the records the spec lets it leave out must list
# what the scan lists). Both reach into libs/mcap/src for the internal encoders.
triprtd_fuzz_target(NAME mcap_lz4 SRCS mcap_lz4_fuzz.cc DEPS triprtd::mcap
  INCLUDES ${PROJECT_SOURCE_DIR}/libs/mcap/src MAX_LEN 65536 SEEDS ${fuzz_seed_dir}/mcap_lz4)
triprtd_fuzz_target(NAME mcap_summary_merge SRCS mcap_summary_merge_fuzz.cc DEPS triprtd::mcap
  INCLUDES ${PROJECT_SOURCE_DIR}/libs/mcap/src MAX_LEN 256 SEEDS ${fuzz_seed_dir}/mcap_summary_merge)

# YAML configs: the loader of each tool's config file.
set(config_loaders offline simulate system biped_params)
set(config_deps_offline triprtd::config)
set(config_deps_simulate triprtd_simulate_support)
set(config_deps_system triprtd::config)  # the launcher's loader is part of its binary
set(config_deps_biped_params triprtd::config)
set(config_seeds_offline ${PROJECT_SOURCE_DIR}/deploy/config/offline.yaml)
set(config_seeds_simulate ${PROJECT_SOURCE_DIR}/deploy/config/simulate_demo.yaml
    ${PROJECT_SOURCE_DIR}/tests/fixtures/simulate_typo.yaml
    ${PROJECT_SOURCE_DIR}/tests/fixtures/fuzz/simulate_sequence_key.yaml)
set(config_seeds_system ${PROJECT_SOURCE_DIR}/deploy/system)
set(config_seeds_biped_params ${PROJECT_SOURCE_DIR}/deploy/config/biped_params.yaml
    ${PROJECT_SOURCE_DIR}/tests/fixtures/biped_params_negative_mass.yaml)
set(index 1)
foreach(loader ${config_loaders})
  set(srcs config_fuzz.cc)
  if(loader STREQUAL "system")
    list(APPEND srcs ${PROJECT_SOURCE_DIR}/tools/launch/system_config.cc)
  endif()
  triprtd_fuzz_target(NAME config_${loader} SRCS ${srcs} DEPS ${config_deps_${loader}}
    INCLUDES ${PROJECT_SOURCE_DIR}/tools/launch DEFINES TRIPRTD_FUZZ_CONFIG=${index}
    MAX_LEN 8192 SEEDS ${config_seeds_${loader}})
  math(EXPR index "${index} + 1")
endforeach()

# The offline bundle's files, one target per kind (seeds: tests/fixtures/fuzz/<kind>.json).
set(index 1)
foreach(kind manifest fits stumbles targetsets gaits reach)
  triprtd_fuzz_target(NAME bundle_${kind} SRCS bundle_file_fuzz.cc
    DEPS triprtd::bundle triprtd::stumble triprtd::targetset triprtd::gait triprtd::reach
    DEFINES TRIPRTD_FUZZ_BUNDLE=${index}
    MAX_LEN 65536 SEEDS ${PROJECT_SOURCE_DIR}/tests/fixtures/fuzz/${kind}.json)
  math(EXPR index "${index} + 1")
endforeach()

# DDS topics: decode as the readers do, then the consuming service's wire code and core.
set(index 1)
foreach(topic SensorState StumbleEvent TrialOutcome HumanPrediction PlanRequest PlanResult
              KneeCommand KneeTorque Health)
  triprtd_fuzz_target(NAME topic_${topic} SRCS topic_fuzz.cc
    DEPS triprtd_arbiter_service triprtd_planner_worker_service triprtd_human_prediction_service
         triprtd_knee_tracker_service
    INCLUDES ${PROJECT_SOURCE_DIR}/services DEFINES TRIPRTD_FUZZ_TOPIC=${index}
    MAX_LEN 1024 SEEDS ${fuzz_seed_dir}/topic_${topic})
  math(EXPR index "${index} + 1")
endforeach()

# Seeds that are written rather than committed: small recordings and one sample per topic.
add_executable(fuzz_seeds fuzz_seeds.cc)
target_link_libraries(fuzz_seeds PRIVATE triprtd::mcap triprtd::transport)
target_include_directories(fuzz_seeds PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tests/libs/mcap
  ${PROJECT_SOURCE_DIR}/libs/mcap/src)
triprtd_apply_warnings(fuzz_seeds)
add_custom_command(OUTPUT ${fuzz_seed_dir}/stamp
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${fuzz_seed_dir}
  COMMAND fuzz_seeds ${fuzz_seed_dir}
  COMMAND ${CMAKE_COMMAND} -E touch ${fuzz_seed_dir}/stamp
  DEPENDS fuzz_seeds
  COMMENT "Writing the fuzz seed corpora"
  VERBATIM)

file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/fuzz_targets.txt CONTENT "${fuzz_manifest}")
add_custom_target(triprtd_fuzzers ALL DEPENDS ${fuzz_targets} ${fuzz_seed_dir}/stamp)
