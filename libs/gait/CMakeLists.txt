triprtd_cc_library(NAME gait
  SRCS
    src/gait.cc
    src/gait_analysis.cc
    src/gait_io.cc
    src/gait_library.cc
    src/gait_optimizer.cc
    src/phase_controller.cc
  DEPS triprtd::biped triprtd::common Eigen3::Eigen
  PRIVATE_DEPS PkgConfig::IPOPT nlohmann_json::nlohmann_json)
