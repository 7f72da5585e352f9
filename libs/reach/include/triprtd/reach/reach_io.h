#pragma once
/// reach.json of the artifact bundle: the joint heel-strike sets of every step length, joint
/// and uniform subinterval, as polynomial zonotopes (centre, dependent generators, exponents,
/// factor ids, independent generators). Readers check every set and name file and field.

#include <filesystem>
#include <string>

#include "triprtd/common/result.h"
#include "triprtd/reach/heel_strike_set.h"

namespace triprtd::reach {

inline constexpr const char* kReachFileName = "reach.json";
inline constexpr int kReachFileFormatVersion = 1;

Result<void> SaveReachTable(const std::filesystem::path& file, const std::string& inputs_hash,
                            const ReachTable& table);
Result<ReachTable> LoadReachTable(const std::filesystem::path& file);

}  // namespace triprtd::reach
