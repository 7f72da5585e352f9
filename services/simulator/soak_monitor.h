#pragma once
/// The latency benchmark's soak view (issue 9): the end-to-end latency per window of requests
/// (drift: the p99 of the first window against the last) and the resident memory of every
/// process of the deployment (from the launcher's status file) and of the bench itself, sampled
/// at the end of each window (growth: the first window's end against the last's — the first
/// window absorbs the allocations every process makes once: histories, pools, caches). The RSS
/// before the first round is kept too, to show that warm-up; and a process that is gone by the
/// end is named, since its RSS can no longer be compared.

#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "triprtd/common/result.h"

namespace triprtd::services {

class SoakMonitor {
 public:
  /// Watches the running processes listed in the launcher's --status-file, and this process.
  static Result<SoakMonitor> FromLaunchStatus(const std::filesystem::path& status_file);
  /// Watches only this process.
  static SoakMonitor SelfOnly();

  /// The RSS of every watched process before the first round (shown, not judged).
  void SampleStart();
  /// One RSS sample of every watched process (VmRSS; 0 once a process is gone).
  void Sample();

  /// {"window", "windows": [{"count","median_us","p99_us","max_us"}…], "p99_first_us",
  ///  "p99_last_us", "p99_last_over_first", "rss_kb": {instance: [...]}, "rss_growth_pct":
  ///  {instance: %}, "rss_growth_max_pct", "rss_growth_max_instance", "rss_start_kb": {instance:
  ///  kB}, "gone": [instances alive at the first sample and not at the last]}. `e2e_us` in order.
  nlohmann::json Json(const std::vector<double>& e2e_us, int window) const;
  static std::string Markdown(const nlohmann::json& soak);

 private:
  struct Watched {
    std::string instance;
    pid_t pid = 0;
    long start_kb = 0;  ///< before the first round; 0 if not sampled
    std::vector<long> rss_kb;
  };
  std::vector<Watched> watched_;
};

/// VmRSS of `pid` [kB] from /proc; 0 if it is gone.
long ResidentKb(pid_t pid);

}  // namespace triprtd::services
