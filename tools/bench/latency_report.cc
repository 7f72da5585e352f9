#include "latency_report.h"

#include <cstdio>

#include "deployment_report.h"

namespace triprtd::bench {
namespace {

using services::LatencyStats;

LatencyStats Stats(std::vector<double> v) { return services::StatsOf(std::move(v)); }

nlohmann::json Json(const LatencyStats& s) {
  return {{"count", s.count}, {"median_us", s.median}, {"p99_us", s.p99}, {"max_us", s.max}};
}

}  // namespace

void PrintBreakdown(const LatencyRun& run) {
  for (const auto& [name, series] :
       {std::pair{"spaced", &run.spaced}, std::pair{"back to back", &run.packed}}) {
    if (series->e2e.empty()) continue;
    const LatencyStats sp = Stats(series->to_prediction), sr = Stats(series->to_request);
    const LatencyStats sf = Stats(series->to_first_result), sl = Stats(series->to_last_result);
    std::printf(
        "breakdown, %s (bench's view, medians/p99 µs): event->HumanPrediction %.0f/%.0f, "
        "->PlanRequest "
        "%.0f/%.0f, ->first PlanResult %.0f/%.0f, ->last PlanResult seen before the command "
        "%.0f/%.0f\n",
        name, sp.median, sp.p99, sr.median, sr.p99, sf.median, sf.p99, sl.median, sl.p99);
    const LatencyStats wr = Stats(series->worker_reach_us), wt = Stats(series->worker_total_us);
    std::printf(
        "breakdown, %s (each worker's own view, medians/p99 µs): reachable set %.0f/%.0f, "
        "request taken -> result written %.0f/%.0f\n",
        name, wr.median, wr.p99, wt.median, wt.p99);
  }
}

LatencyReport MakeLatencyReport(const LatencyRun& run, const services::SoakMonitor& monitor) {
  LatencyReport out;
  const LatencyStats a = Stats(run.spaced.e2e), b = Stats(run.bare), c = Stats(run.sequential);
  const LatencyStats p = Stats(run.packed.e2e);
  const int fallbacks = run.spaced.fallbacks;
  out.lost = run.spaced.lost + run.packed.lost;
  nlohmann::json& j = out.json;
  j = {{"end_to_end", Json(a)},
       {"gap_ms", run.gap_ms},
       {"end_to_end_back_to_back", Json(p)},
       {"bare_round_trip", Json(b)},
       {"sequential_in_process", Json(c)},
       {"fallbacks", fallbacks},
       {"fallbacks_back_to_back", run.packed.fallbacks},
       {"lost", out.lost},
       {"workers", run.workers},
       {"profile", run.profile},
       {"ratio_end_to_end_over_bare_median", b.median > 0 ? a.median / b.median : 0.0},
       {"ratio_end_to_end_over_sequential_median", c.median > 0 ? a.median / c.median : 0.0},
       {"targets", {{"median_us", 2000}, {"p99_us", 5000}}},
       {"note", run.note}};
  const nlohmann::json soak_view = monitor.Json(run.spaced.e2e, run.window);
  j["soak"] = soak_view;
  if (soak_view["rss_growth_max_pct"].get<double>() > run.max_rss_growth_pct) {
    out.soak_failures.push_back(
        "RSS of " + soak_view["rss_growth_max_instance"].get<std::string>() + " grew by " +
        std::to_string(soak_view["rss_growth_max_pct"].get<double>()) + " %");
  }
  for (const auto& instance : soak_view["gone"]) {
    out.soak_failures.push_back(instance.get<std::string>() + " exited during the soak");
  }
  if (soak_view.value("p99_last_over_first", 0.0) > run.max_p99_ratio) {
    out.soak_failures.push_back("p99 of the last window is " +
                                std::to_string(soak_view["p99_last_over_first"].get<double>()) +
                                " times the first's");
  }
  j["soak"]["limits"] = {{"max_rss_growth_pct", run.max_rss_growth_pct},
                         {"max_p99_ratio", run.max_p99_ratio}};
  j["soak"]["failures"] = out.soak_failures;
  char packed_row[256] = "";
  if (!run.packed.e2e.empty()) {
    std::snprintf(packed_row, sizeof packed_row,
                  "| the same, back to back (the next stumble as soon as the command is in) | %d | "
                  "%.0f | %.0f | %.0f |\n",
                  p.count, p.median, p.p99, p.max);
  }
  const char* why = run.gap_ms > 0 ? "A stumble comes at most once a step (about 1 s), so each one "
                                     "meets an idle deployment; the "
                                     "back-to-back row is the saturated case, where the workers "
                                     "not needed for the last decision "
                                     "are still busy when the next stumble comes."
                                   : "Back to back: the next stumble as soon as the command is in, "
                                     "while the workers not needed "
                                     "for the last decision are still busy (the saturated case).";
  char md[4096];  // with a --note of up to 1000 characters
  std::snprintf(
      md, sizeof md,
      "# Latency: stumble event → knee command over DDS\n\n%s"
      "Profile %s, %d planner workers, this 2-core machine; %d rounds %d ms apart (%d lost, %d "
      "explicit "
      "fallbacks). %s\n\n"
      "| | count | median [µs] | p99 [µs] | max [µs] |\n|---|---|---|---|---|\n"
      "| StumbleEvent → KneeCommand (prediction, %d workers, arbiter) | %d | %.0f | %.0f | %.0f |\n"
      "%s"
      "| bare DDS round trip between two processes | %d | %.0f | %.0f | %.0f |\n"
      "| sequential in-process planner, %d subproblems | %d | %.0f | %.0f | %.0f |\n\n"
      "Targets (first row): median ≤ 2000 µs, p99 ≤ 5000 µs. Ratios of medians: end to end / bare "
      "round "
      "trip = %.1f, end to end / sequential in process = %.2f.\n",
      run.note.empty() ? "" : (run.note + "\n\n").c_str(), run.profile.c_str(), run.workers,
      run.requests, run.gap_ms, out.lost, fallbacks, why, run.workers, a.count, a.median, a.p99,
      a.max, packed_row, b.count, b.median, b.p99, b.max, run.workers, c.count, c.median, c.p99,
      c.max, b.median > 0 ? a.median / b.median : 0.0, c.median > 0 ? a.median / c.median : 0.0);
  out.markdown = md;
  if (run.requests >= 2 * run.window) out.markdown += services::SoakMonitor::Markdown(soak_view);
  return out;
}

}  // namespace triprtd::bench
