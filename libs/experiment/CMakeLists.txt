triprtd_cc_library(NAME experiment
  SRCS src/experiment.cc src/landing.cc src/onset.cc src/robustness.cc
  DEPS triprtd::common triprtd::planner triprtd::reach triprtd::stumble triprtd::targetset triprtd::tracking)
