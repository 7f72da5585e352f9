#pragma once
/// Configuration of the offline pipeline (deploy/config/offline.yaml documents every key).

#include <filesystem>
#include <string>

#include "triprtd/common/result.h"
#include "triprtd/gait/gait_analysis.h"
#include "triprtd/gait/gait_design.h"

namespace triprtd::offline {

struct OfflineConfig {
  std::filesystem::path file;         ///< the config file itself
  std::string text;                   ///< its content (hashed into the bundle manifest)
  std::filesystem::path params_file;
  std::string parameter_set = "rabbit";
  std::filesystem::path seed_simulation;
  double step_length_min = 0.30, step_length_max = 0.55;
  int step_length_count = 10;
  gait::GaitDesign design;            ///< step_length is set per gait
  gait::AnalysisSettings analysis;
};

/// Loads and checks the file; errors name the file, line and key.
Result<OfflineConfig> LoadOfflineConfig(const std::filesystem::path& file);


}  // namespace triprtd::offline
