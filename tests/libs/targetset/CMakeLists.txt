triprtd_cc_test(NAME targetset_test SRCS polygon_set_test.cc DEPS triprtd::targetset)
