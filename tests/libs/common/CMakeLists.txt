triprtd_cc_test(NAME common_test
  SRCS check_test.cc file_io_test.cc log_test.cc rng_test.cc
  DEPS triprtd::common)
