# The arbiter: the service class (tests link it) and the binary.
add_library(triprtd_arbiter_service STATIC arbiter_service.cc wire.cc)
target_include_directories(triprtd_arbiter_service PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(triprtd_arbiter_service PUBLIC triprtd_service_support)
triprtd_apply_warnings(triprtd_arbiter_service)
triprtd_cc_binary(NAME triprtd_arbiter SRCS main.cc DEPS triprtd_arbiter_service)
