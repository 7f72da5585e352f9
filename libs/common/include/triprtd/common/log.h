#pragma once
/// The one logging facade (spdlog). Libraries do not log in hot paths; programs configure
/// the level once in main.

#include <memory>
#include <string_view>

#include <spdlog/spdlog.h>

#include "triprtd/common/result.h"

namespace triprtd {

/// The project logger ("triprtd"), created on first use, writing to stderr.
spdlog::logger& Log();

/// Sets the level from its name: trace, debug, info, warn, error, critical, off.
Result<void> SetLogLevel(std::string_view level_name);

}  // namespace triprtd
