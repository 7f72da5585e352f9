#pragma once
/// The `gaits` stage of the offline pipeline: solve, check, store, report and plot the gait
/// library in the artifact bundle.

#include <filesystem>

#include "triprtd/config/offline_config.h"

namespace triprtd::offline {

using config::KneeTrackingFor;
using config::OfflineConfig;
using config::StumbleScenario;
using config::ToeCatchFor;

struct StageOptions {
  std::filesystem::path bundle_dir = "out/bundle";
  std::filesystem::path plot_dir;  ///< gnuplot scripts
  bool force = false;              ///< rebuild even if the bundle is up to date
  bool plots = true;
};

/// Runs the stage; returns the process exit code (0: every gait passed, 3: some step length
/// has no gait, which the report names, 1: could not run).
int RunGaitStage(const OfflineConfig& config, const StageOptions& options);

}  // namespace triprtd::offline
