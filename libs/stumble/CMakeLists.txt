triprtd_cc_library(NAME stumble
  SRCS src/trajectory_fit.cc
  DEPS triprtd::common Eigen3::Eigen)
