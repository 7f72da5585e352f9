triprtd_cc_test(NAME transport_test
  SRCS participant_test.cc endpoint_test.cc health_publisher_test.cc stop_signal_test.cc
       shm_cleanup_test.cc wire_format_test.cc raw_endpoint_test.cc
       topic_type_test.cc topic_docs_test.cc
  DEPS triprtd::transport)
target_include_directories(transport_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(transport_test PRIVATE TRIPRTD_TEST_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
