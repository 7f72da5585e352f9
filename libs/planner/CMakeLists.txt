triprtd_cc_library(NAME planner
  SRCS src/planner.cc src/ipopt_solver.cc src/step_safety.cc
  DEPS triprtd::common triprtd::reach triprtd::targetset triprtd::tracking Eigen3::Eigen Boost::headers
  PRIVATE_DEPS PkgConfig::IPOPT)
