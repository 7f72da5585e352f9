triprtd_cc_library(NAME targetset
  SRCS src/convex_hull.cc src/polygon_set.cc src/target_set.cc src/target_set_io.cc
  DEPS triprtd::common triprtd::biped triprtd::gait triprtd::stumble triprtd::tracking Eigen3::Eigen
  PRIVATE_DEPS CGAL::CGAL nlohmann_json::nlohmann_json)
