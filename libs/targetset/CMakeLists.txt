triprtd_cc_library(NAME targetset
  SRCS src/convex_hull.cc src/polygon_set.cc
  DEPS triprtd::common Eigen3::Eigen
  PRIVATE_DEPS CGAL::CGAL)
