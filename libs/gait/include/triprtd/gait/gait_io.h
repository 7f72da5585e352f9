#pragma once
/// The gait library file (gaits.json) of the artifact bundle.

#include <filesystem>
#include <string>
#include <vector>

#include "triprtd/common/result.h"
#include "triprtd/gait/gait_library.h"

namespace triprtd::gait {

inline constexpr int kGaitFileFormatVersion = 1;
inline constexpr const char* kGaitFileName = "gaits.json";

/// Writes every entry (failed ones too, with their error, so a report can say why) with the
/// solve report and the full-model checks. Written to a temporary name and renamed.
Result<void> SaveGaitLibrary(const std::filesystem::path& file, const std::string& parameter_set,
                             const std::vector<GaitEntry>& entries);

/// Reads the gaits back (only the entries that passed); errors name the file and field.
Result<std::vector<Gait>> LoadGaitLibrary(const std::filesystem::path& file);

}  // namespace triprtd::gait
