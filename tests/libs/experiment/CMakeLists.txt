triprtd_cc_test(NAME experiment_test
  SRCS report_test.cc
  DEPS triprtd::experiment nlohmann_json::nlohmann_json)
