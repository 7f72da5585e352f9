#pragma once
/// The `stumbles`, `fits` and `targetsets` stages of the offline pipeline. Each verifies its
/// inputs against the bundle manifest (a corrupted or truncated file is refused, named),
/// skips itself when its output is up to date with its inputs, shows progress, and records
/// its output with a checksum.

#include "gait_stage.h"

namespace triprtd::offline {

/// Exit codes as RunGaitStage: 0 done, 1 could not run, 2 bad input, 3 finished but a check
/// failed (named in the output and the report).
int RunStumbleStage(const OfflineConfig& config, const StageOptions& options);
int RunFitStage(const OfflineConfig& config, const StageOptions& options);
int RunTargetSetStage(const OfflineConfig& config, const StageOptions& options);

}  // namespace triprtd::offline
