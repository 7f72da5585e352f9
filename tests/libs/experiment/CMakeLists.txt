triprtd_cc_test(NAME experiment_test
  SRCS summary_test.cc
  DEPS triprtd::experiment)
