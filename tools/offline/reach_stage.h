#pragma once
/// The `reach` stage: the heel-strike joint reachable sets of every step length, joint and
/// K_h/K_p subinterval into reach.json, with a sampled containment and tightness check.

#include "gait_stage.h"

namespace triprtd::offline {

/// Exit codes: 0 done, 1 could not run, 2 bad input, 3 a sampled heel strike fell outside X_R.
int RunReachStage(const OfflineConfig& config, const StageOptions& options);

}  // namespace triprtd::offline
