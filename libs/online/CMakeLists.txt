triprtd_cc_library(NAME online
  SRCS src/planning_context.cc src/worker_core.cc src/worker_group.cc src/arbiter_core.cc src/predictor.cc
       src/knee_tracker_core.cc
  DEPS triprtd::common triprtd::biped triprtd::stumble triprtd::reach triprtd::targetset
       triprtd::planner triprtd::tracking triprtd::gait
  PRIVATE_DEPS triprtd::bundle)
