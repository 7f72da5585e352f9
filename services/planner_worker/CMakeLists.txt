# The planner worker: the service class (tests link it) and the binary.
add_library(triprtd_planner_worker_service STATIC planner_worker_service.cc wire.cc)
target_include_directories(triprtd_planner_worker_service PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(triprtd_planner_worker_service PUBLIC triprtd_service_support)
triprtd_apply_warnings(triprtd_planner_worker_service)
triprtd_cc_binary(NAME triprtd_planner_worker SRCS main.cc DEPS triprtd_planner_worker_service)
