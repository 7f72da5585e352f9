#pragma once
/// The obstacle's severity grid (the stumble issue): the library rebuilt for every pair of
/// catch end (release_phase) and human strength (hold_torque_limit), with the rest of the
/// bundle's obstacle scenario as it is, each cell with its recoveries, the nominal knee's
/// successes and where the failures happened. Writes severity.md into the bundle folder; the
/// bundle itself is not changed.

#include <vector>

#include "gait_stage.h"

namespace triprtd::offline {

struct SeverityGrid {
  std::vector<double> release_phases = {0.65, 0.7, 0.75, 0.8};  ///< s at release [-]
  std::vector<double> strengths = {10, 20, 40, 60};             ///< [N·m]
  int knee_grid = 0;  ///< knee-plan cells per axis; 0: the config's
};

/// 0 written, 1 could not run, 2 bad input (named).
int RunSeverityStudy(const OfflineConfig& config, const StageOptions& options,
                     const SeverityGrid& grid);

}  // namespace triprtd::offline
