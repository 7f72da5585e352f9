triprtd_cc_library(NAME online
  SRCS src/planning_context.cc src/worker_core.cc src/arbiter_core.cc src/predictor.cc
  DEPS triprtd::common triprtd::biped triprtd::stumble triprtd::reach triprtd::targetset
       triprtd::planner
  PRIVATE_DEPS triprtd::bundle)
