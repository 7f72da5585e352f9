# The tests decode files by hand (zlib's crc32, libzstd), independently of the library.
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
find_package(ZLIB REQUIRED)
triprtd_cc_test(NAME mcap_test SRCS mcap_test.cc DEPS triprtd::mcap PkgConfig::ZSTD PkgConfig::LZ4 ZLIB::ZLIB)
# The `mcap` label (ctest -L mcap) for the discovered gtests: this include runs after the
# discovery's, which lists them in mcap_test_TESTS.
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/mcap_test_labels.cmake
  "if(mcap_test_TESTS)\n  set_tests_properties(\${mcap_test_TESTS} PROPERTIES LABELS mcap)\nendif()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES
  ${CMAKE_CURRENT_BINARY_DIR}/mcap_test_labels.cmake)

# Conformance with the reference TypeScript implementation (@mcap/core, tools/mcap_check):
# sample recordings written here must pass its indexed and streaming readers.
add_executable(mcap_sample_writer mcap_sample_writer.cc)
target_link_libraries(mcap_sample_writer PRIVATE triprtd::mcap nlohmann_json::nlohmann_json)
triprtd_apply_warnings(mcap_sample_writer)
add_test(NAME McapNodeConformance
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_node_check.sh $<TARGET_FILE:mcap_sample_writer>
          ${PROJECT_SOURCE_DIR}/tools/mcap_check ${CMAKE_CURRENT_BINARY_DIR}/conformance)
set_tests_properties(McapNodeConformance PROPERTIES LABELS mcap SKIP_RETURN_CODE 77 TIMEOUT 300)

# Files the reader did not write: every record-layout variant, by the reference writer
# (tools/mcap_check/make_variants.mjs; lz4/zstd chunks from the Debian tools), read as written.
add_test(NAME McapLayoutVariants
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layout_variants_test.sh $<TARGET_FILE:triprtd_replay>
          ${PROJECT_SOURCE_DIR}/tools/mcap_check ${CMAKE_CURRENT_BINARY_DIR}/layout_variants)
set_tests_properties(McapLayoutVariants PROPERTIES LABELS mcap SKIP_RETURN_CODE 77 TIMEOUT 300)
