triprtd_cc_test(NAME config_test
  SRCS config_node_test.cc biped_params_test.cc
  DEPS triprtd::config)
target_include_directories(config_test PRIVATE ${PROJECT_SOURCE_DIR}/tests)
