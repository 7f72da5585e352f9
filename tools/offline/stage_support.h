#pragma once
/// What every bundle stage after `gaits` shares: verified inputs with a hash that says when the
/// stage is up to date, recording its output in the manifest, a parallel loop, formatting.

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "gait_stage.h"
#include "triprtd/biped/model.h"
#include "triprtd/bundle/manifest.h"

namespace triprtd::offline {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point start);

/// The model and the verified manifest of a stage's inputs.
struct Inputs {
  std::unique_ptr<biped::BipedModel> model;
  bundle::Manifest manifest;
  std::string hash;  ///< program, the config sections read, checksums of the input files
};

/// The common start of a stage: verified inputs, or the exit code to stop with (2: bad or
/// missing input, named; 0: `output` is up to date with its inputs).
std::optional<int> BeginStage(const char* stage, const OfflineConfig& config,
                              const StageOptions& options, const std::vector<std::string>& sections,
                              const std::vector<std::pair<std::string, int>>& files,
                              const std::string& output, int output_version, Inputs* in);

/// Records `name` with its checksum in the manifest; returns an exit code (0 or 1).
int Record(const StageOptions& options, const std::string& name, int version);

/// Writes a stage's report (Markdown) atomically; returns an exit code (0, or 1 after saying
/// which file could not be written).
int WriteReportFile(const std::filesystem::path& file, const std::string& text);

/// Runs work(i) for i in [0, n) on up to hardware_concurrency threads.
void ParallelFor(int n, const std::function<void(int)>& work);

std::string Fixed(double v, int digits);

}  // namespace triprtd::offline
