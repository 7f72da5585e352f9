triprtd_cc_library(NAME reach
  SRCS src/poly_zonotope.cc src/heel_strike_set.cc src/reach_io.cc
  DEPS triprtd::common triprtd::biped triprtd::stumble Eigen3::Eigen Boost::headers
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
