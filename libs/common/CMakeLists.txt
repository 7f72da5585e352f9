triprtd_cc_library(NAME common
  SRCS src/check.cc src/file_io.cc src/log.cc src/rng.cc
  DEPS Eigen3::Eigen spdlog::spdlog)
