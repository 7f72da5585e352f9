triprtd_cc_test(NAME tools_bench_outage_report_test
  SRCS outage_report_test.cc
  DEPS triprtd_outage_analysis)
