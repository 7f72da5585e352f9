triprtd_cc_test(NAME stumble_test SRCS trajectory_fit_test.cc DEPS triprtd::stumble)
