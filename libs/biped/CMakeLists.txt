triprtd_cc_library(NAME biped
  SRCS
    src/hybrid_simulator.cc
    src/impact.cc
    src/joint_pd_controller.cc
    src/model.cc
    src/params.cc
    src/phase.cc
    src/toe_obstacle.cc
  DEPS triprtd::common Eigen3::Eigen
  PRIVATE_DEPS Boost::headers)
