#pragma once
/// Writes the tool's tabular outputs: the sampled trajectory, one row per step, and a JSON
/// summary of the run.

#include <filesystem>

#include "simulate_config.h"
#include "triprtd/biped/hybrid_simulator.h"
#include "triprtd/biped/model.h"
#include "triprtd/common/result.h"

namespace triprtd::simulate {

/// How the run went in wall-clock terms.
struct RunStats {
  double simulated_time = 0.0;  ///< final time − start time [s]
  double wall_time = 0.0;       ///< time spent in Simulate() [s]
  /// Simulated seconds per wall-clock second (> 1 is faster than real time).
  double real_time_factor() const { return wall_time > 0.0 ? simulated_time / wall_time : 0.0; }
};

/// Number of steps that ended in an accepted heel strike (an aborted last step is not one).
int CompletedSteps(const biped::SimulationResult& result);

/// trajectory.csv: one row per sample with t, step, flag, q, q̇, u, θ, θ̇, energy, the
/// stance-foot world x and the world positions of the hip, COM and swing foot [SI].
Result<void> WriteTrajectoryCsv(const std::filesystem::path& file, const biped::BipedModel& model,
                                const biped::SimulationResult& result);

/// steps.csv: one row per StepRecord (completed steps plus an aborted one on a fall).
Result<void> WriteStepsCsv(const std::filesystem::path& file,
                           const biped::SimulationResult& result);

/// summary.json: status, fall reason and detail, steps, final time, work and timing.
Result<void> WriteSummaryJson(const std::filesystem::path& file, const SimulateConfig& config,
                              const biped::SimulationResult& result, const RunStats& stats);

}  // namespace triprtd::simulate
