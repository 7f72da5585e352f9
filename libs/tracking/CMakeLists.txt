triprtd_cc_library(NAME tracking
  SRCS src/knee_trajectory.cc src/knee_tracker.cc
  DEPS triprtd::common triprtd::biped triprtd::gait triprtd::stumble Eigen3::Eigen)
