#pragma once
/// Writing artifact files so that a reader never sees half a file: the text goes to
/// `<file>.tmp` and is renamed over `file` (atomic on POSIX within one file system). A crash
/// mid-write leaves the old file, or none, never a truncated one.

#include <filesystem>
#include <string_view>

#include "triprtd/common/result.h"

namespace triprtd {

/// Errors name the file and what failed.
Result<void> WriteFileAtomically(const std::filesystem::path& file, std::string_view text);

}  // namespace triprtd
