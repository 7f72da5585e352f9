#pragma once
/// The biped's parameter sets from a file (deploy/config/biped_params.yaml documents them).

#include <filesystem>
#include <string_view>

#include "triprtd/biped/params.h"
#include "triprtd/common/result.h"

namespace triprtd::config {

/// Loads parameter set `set_name` from `file`. Errors name the file, line and key; an unknown
/// set lists the ones that exist.
Result<biped::BipedParams> LoadBipedParams(const std::filesystem::path& file,
                                           std::string_view set_name);

}  // namespace triprtd::config
