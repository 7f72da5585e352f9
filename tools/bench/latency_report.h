#pragma once
/// The latency benchmark's report: latency.json and latency.md (medians, p99 and the ratios of
/// the round series, the bare round trip and the in-process planner; the soak view and its
/// limits).

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "latency_rounds.h"

namespace triprtd::bench {

struct LatencyRun {
  RoundSeries spaced, packed;            ///< --gap-ms apart; back to back (maybe empty)
  std::vector<double> bare, sequential;  ///< [µs]
  int requests = 0, gap_ms = 0, workers = 10, window = 1000;
  int worker_processes = 10;     ///< planner_worker processes hosting the workers
  std::string solver = "exact";  ///< the deployment's; the sequential baseline uses the same
  int sequential_deadlines = 0;  ///< Ipopt deadlines hit by the sequential baseline
  /// Rounds whose command equals the in-process planner's decision (exact path; −1: not compared).
  int same_decisions = -1, same_decisions_back_to_back = -1;
  std::string profile, note;
  double max_rss_growth_pct = 5.0, max_p99_ratio = 1.5;
};

struct LatencyReport {
  nlohmann::json json;
  std::string markdown;
  std::vector<std::string> soak_failures;  ///< limits broken (only judged with --soak)
  int lost = 0;
};

LatencyReport MakeLatencyReport(const LatencyRun& run, const services::SoakMonitor& monitor);
/// With --breakdown: where the time goes, per series (the bench's view and the workers').
void PrintBreakdown(const LatencyRun& run);

}  // namespace triprtd::bench
