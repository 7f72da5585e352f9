triprtd_cc_library(NAME bundle
  SRCS src/manifest.cc
  DEPS triprtd::common
  PRIVATE_DEPS OpenSSL::Crypto nlohmann_json::nlohmann_json)
