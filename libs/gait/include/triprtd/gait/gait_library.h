#pragma once
/// Building the library of periodic gaits, one per step length, by continuation: the first
/// solve starts from a fit of a simulated PD-controlled step, each next one from its
/// neighbour's solution.

#include <functional>
#include <string>
#include <vector>

#include "triprtd/biped/hybrid_simulator.h"
#include "triprtd/gait/gait_analysis.h"
#include "triprtd/gait/gait_optimizer.h"

namespace triprtd::gait {

/// Bézier fit of one simulated step (samples of `step_index` in `result`), as a solve seed.
/// Fails if the step has fewer than 20 samples or θ does not increase over it.
Result<GaitGuess> GuessFromSimulatedStep(const biped::SimulationResult& result, int step_index);

/// The outcome for one step length.
struct GaitEntry {
  double step_length = 0;
  bool ok = false;
  std::string error;  ///< why no gait was found or a check failed (empty if ok)
  SolveReport report;
  Gait gait;
  GaitAnalysis analysis;
};

/// Called after each step length with (index in the solve order, count, entry).
using GaitProgress = std::function<void(int, int, const GaitEntry&)>;

/// Solves and checks every step length. Entries come back in the order of `step_lengths`.
/// The continuation starts at the step length closest to `seed_step_length`.
std::vector<GaitEntry> BuildGaitLibrary(const biped::BipedModel& model, const GaitDesign& design,
                                        const std::vector<double>& step_lengths,
                                        const GaitGuess& seed, double seed_step_length,
                                        const AnalysisSettings& analysis,
                                        const GaitProgress& progress = {});

}  // namespace triprtd::gait
