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
    const LatencyStats sp = Stats(series->to_prediction);
    const LatencyStats sf = Stats(series->to_first_result), sl = Stats(series->to_last_result);
    std::printf(
        "breakdown, %s (bench's view, medians/p99 µs): event->HumanPrediction %.0f/%.0f, "
        "->first PlanResult %.0f/%.0f, ->last PlanResult seen before the command %.0f/%.0f\n",
        name, sp.median, sp.p99, sf.median, sf.p99, sl.median, sl.p99);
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
       {"worker_processes", run.worker_processes},
       {"solver", run.solver},
       {"same_decisions", run.same_decisions},
       {"same_decisions_back_to_back", run.same_decisions_back_to_back},
       {"sequential_ipopt_deadlines", run.sequential_deadlines},
       {"result_statuses", run.spaced.result_statuses},
       {"result_statuses_back_to_back", run.packed.result_statuses},
       {"profile", run.profile},
       {"ratio_end_to_end_over_bare_median", b.median > 0 ? a.median / b.median : 0.0},
       {"ratio_end_to_end_over_sequential_median", c.median > 0 ? a.median / c.median : 0.0},
       {"targets", {{"median_us", 1500}, {"p99_us", 4000}}},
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
      "Profile %s, %d planner workers in %d processes, solver %s, this 2-core machine; %d rounds "
      "%d ms apart (%d lost, %d explicit fallbacks). %s\n\n"
      "| | count | median [µs] | p99 [µs] | max [µs] |\n|---|---|---|---|---|\n"
      "| StumbleEvent → KneeCommand (prediction, %d workers in %d processes, arbiter) | %d | %.0f "
      "| %.0f | %.0f |\n"
      "%s"
      "| bare DDS round trip between two processes | %d | %.0f | %.0f | %.0f |\n"
      "| sequential in-process planner (%s), %d subproblems | %d | %.0f | %.0f | %.0f |\n\n"
      "Targets (first row, exact path): median ≤ 1500 µs, p99 ≤ 4000 µs. Ratios of medians: end "
      "to end / bare round trip = %.1f, end to end / sequential in process = %.2f.\n",
      run.note.empty() ? "" : (run.note + "\n\n").c_str(), run.profile.c_str(), run.workers,
      run.worker_processes, run.solver.c_str(), run.requests, run.gap_ms, out.lost, fallbacks, why,
      run.workers, run.worker_processes, a.count, a.median, a.p99, a.max, packed_row, b.count,
      b.median, b.p99, b.max, run.solver.c_str(), run.workers, c.count, c.median, c.p99, c.max,
      b.median > 0 ? a.median / b.median : 0.0, c.median > 0 ? a.median / c.median : 0.0);
  out.markdown = md;
  if (run.same_decisions >= 0) {
    out.markdown +=
        "\nSame decision as the in-process planner: " + std::to_string(run.same_decisions) + " / " +
        std::to_string(run.spaced.rounds.size()) + " rounds";
    if (run.same_decisions_back_to_back >= 0) {
      out.markdown += ", back to back " + std::to_string(run.same_decisions_back_to_back) + " / " +
                      std::to_string(run.packed.rounds.size());
    }
    out.markdown += ".\n";
  }
  if (!run.spaced.result_statuses.empty()) {
    out.markdown += "\nPlanResults of the measured rounds by status:";
    for (const auto& [status, n] : run.spaced.result_statuses)
      out.markdown += " " + status + " " + std::to_string(n);
    if (run.solver == "ipopt") {
      out.markdown += "; the sequential Ipopt baseline hit its deadline " +
                      std::to_string(run.sequential_deadlines) + " times";
    }
    out.markdown += ".\n";
  }
  if (run.requests >= 2 * run.window) out.markdown += services::SoakMonitor::Markdown(soak_view);
  return out;
}

}  // namespace triprtd::bench
