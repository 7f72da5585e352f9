triprtd_cc_test(NAME bundle_test SRCS manifest_test.cc DEPS triprtd::bundle)
