#include "triprtd/common/log.h"

#include <string>

#include <spdlog/sinks/stdout_color_sinks.h>

namespace triprtd {

spdlog::logger& Log() {
  // Function-local static: thread-safe creation, one logger for the whole process.
  static std::shared_ptr<spdlog::logger> logger = [] {
    auto created = spdlog::stderr_color_mt("triprtd");
    created->set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");
    return created;
  }();
  return *logger;
}

Result<void> SetLogLevel(std::string_view level_name) {
  const spdlog::level::level_enum level = spdlog::level::from_str(std::string(level_name));
  // from_str maps unknown names to "off"; only accept "off" when it was asked for.
  if (level == spdlog::level::off && level_name != "off") {
    return Fail("unknown log level '" + std::string(level_name) +
                "' (expected trace, debug, info, warn, error, critical or off)");
  }
  Log().set_level(level);
  return {};
}

}  // namespace triprtd
