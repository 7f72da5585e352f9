# triprtd_config: config files derived from the project's (README.md). The target is
# triprtd_config_cli (triprtd_config is libs/config's library).
triprtd_cc_binary(NAME triprtd_config_cli SRCS main.cc DEPS triprtd::config CLI11::CLI11)
set_target_properties(triprtd_config_cli PROPERTIES OUTPUT_NAME triprtd_config)
