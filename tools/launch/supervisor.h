#pragma once
/// Starts the processes of a system file, watches them, and stops them all (README.md).

#include <chrono>
#include <filesystem>
#include <vector>

#include "system_config.h"

namespace triprtd::launch {

struct LaunchOptions {
  /// When a service exits unexpectedly: kRestart follows each service's RestartPolicy (one
  /// with `restart: never`, or past its limit, stops everything); kStop stops everything at
  /// once; kKeep only reports it.
  enum class OnFailure { kRestart, kStop, kKeep };
  OnFailure on_failure = OnFailure::kRestart;
  std::chrono::milliseconds settle{0};           ///< services → driver start
  std::chrono::milliseconds stop_timeout{5000};  ///< SIGTERM → SIGKILL
  std::filesystem::path status_file;             ///< empty: none
  std::filesystem::path log_dir;                 ///< empty: children share our stdout/stderr
};

/// Exit codes besides the driver's own.
inline constexpr int kExitClean = 0;
inline constexpr int kExitFailed = 1;  ///< a process failed, would not start, or needed SIGKILL

/// Runs `processes` (ExpandProcesses order: services, then the driver) until the driver exits,
/// a service fails (OnFailure::kStop, or past its restart limit), or SIGINT/SIGTERM arrives;
/// then stops everything. Returns the launcher's exit code: the driver's when it ran to its end
/// and ended nonzero, else kExitClean if no service exited before the stop (a respawned one
/// counts: the system kept serving, but a crash is never a clean run) and every process
/// stopped cleanly, else kExitFailed.
/// SIGINT, SIGTERM and SIGCHLD must be blocked in the calling thread (and every other).
int RunSystem(const SystemConfig& config, const std::vector<ProcessSpec>& processes,
              const LaunchOptions& options);

}  // namespace triprtd::launch
