# Configuration files to plain structs: read by mains and tools only, never by another
# library; yaml-cpp is private to it.
triprtd_cc_library(NAME config
  SRCS src/config_node.cc src/biped_params.cc src/offline_config.cc
  DEPS triprtd::common triprtd::biped triprtd::gait triprtd::stumble triprtd::targetset
       triprtd::tracking triprtd::planner
  PRIVATE_DEPS yaml-cpp)
