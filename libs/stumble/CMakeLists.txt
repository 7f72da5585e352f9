triprtd_cc_library(NAME stumble
  SRCS src/trajectory_fit.cc src/swing_leg_ik.cc src/toe_catch.cc src/recovery_library.cc
       src/stumble_fits.cc src/stumble_io.cc src/human_variant.cc
  DEPS triprtd::common triprtd::biped triprtd::gait Eigen3::Eigen
  PRIVATE_DEPS nlohmann_json::nlohmann_json)
