triprtd_cc_test(NAME idl_test SRCS schema_test.cc DEPS triprtd::idl)
