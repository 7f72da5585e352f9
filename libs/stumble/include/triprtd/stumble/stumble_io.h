#pragma once
/// Bundle files of the stumble stages: stumbles.json (the recovery library with each trial's
/// stumble-step samples) and fits.json (the eq. 9 coefficients, time scales, onset states and
/// fit quality). Readers name the file and the field that is wrong.

#include <filesystem>
#include <string>
#include <vector>

#include "triprtd/common/result.h"
#include "triprtd/stumble/recovery_library.h"
#include "triprtd/stumble/stumble_fits.h"

namespace triprtd::stumble {

inline constexpr const char* kStumbleFileName = "stumbles.json";
inline constexpr const char* kFitFileName = "fits.json";
inline constexpr int kStumbleFileFormatVersion = 1;
inline constexpr int kFitFileFormatVersion = 1;

/// `inputs_hash` identifies what produced the file (config and input files), so a stage can
/// tell whether it is up to date.
Result<void> SaveRecoveries(const std::filesystem::path& file, const std::string& inputs_hash,
                            const std::vector<StepLengthRecoveries>& library);
Result<std::vector<StepLengthRecoveries>> LoadRecoveries(const std::filesystem::path& file,
                                                         std::string* inputs_hash = nullptr);

Result<void> SaveFits(const std::filesystem::path& file, const std::string& inputs_hash,
                      const std::vector<StepLengthFit>& fits);
Result<std::vector<StepLengthFit>> LoadFits(const std::filesystem::path& file,
                                            std::string* inputs_hash = nullptr);

/// The inputs_hash recorded in a JSON bundle file, or an error naming the file.
Result<std::string> ReadInputsHash(const std::filesystem::path& file);

}  // namespace triprtd::stumble
