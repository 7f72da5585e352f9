#pragma once
/// targetsets.json of the artifact bundle: per step length X_T in H- and V-representation, the
/// raw hull, the labelled samples and the shrink report. Readers name the file and field.

#include <filesystem>
#include <string>
#include <vector>

#include "triprtd/common/result.h"
#include "triprtd/targetset/target_set.h"

namespace triprtd::targetset {

inline constexpr const char* kTargetSetFileName = "targetsets.json";
inline constexpr int kTargetSetFileFormatVersion = 1;

Result<void> SaveTargetSets(const std::filesystem::path& file, const std::string& inputs_hash,
                            const std::vector<TargetSet>& sets);
/// Checks on load: the H-representation has unit normals and every vertex satisfies it.
Result<std::vector<TargetSet>> LoadTargetSets(const std::filesystem::path& file);

}  // namespace triprtd::targetset
