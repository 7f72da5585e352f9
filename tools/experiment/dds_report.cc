#include "dds_report.h"

#include <cstdio>
#include <sstream>

namespace triprtd::experiment {

nlohmann::json DeploymentJson(const services::DeploymentSummary& s) {
  const auto stats = [](const services::LatencyStats& l) {
    return nlohmann::json{
        {"count", l.count}, {"median_us", l.median}, {"p99_us", l.p99}, {"max_us", l.max}};
  };
  return {{"where", s.where},
          {"rounds", s.rounds},
          {"missing_commands", s.missing_commands},
          {"requests_without_command", s.requests_without_command},
          {"fallbacks", s.fallbacks},
          {"missing_plan_results", s.missing_results},
          {"event_to_command", stats(s.event_to_command_us)},
          {"tick_round_trip", stats(s.tick_round_trip_us)},
          {"ticks", s.ticks},
          {"ticks_waited_for_command", s.waited_ticks},
          {"messages", {{"written_by_simulator", s.written}, {"taken_by_simulator", s.taken}}},
          {"comparison_with_in_process",
           {{"decisions_compared", s.decisions_compared},
            {"decisions_equal", s.decisions_equal},
            {"subproblems_compared", s.subproblems_compared},
            {"feasible_sets_equal", s.feasible_sets_equal},
            {"trials_compared", s.trials_compared},
            {"trial_outcomes_equal", s.trial_outcomes_equal},
            {"landings_equal", s.landings_equal},
            {"max_kp_difference", s.max_kp_difference},
            {"max_interval_end_difference", s.max_interval_difference},
            {"mismatches", s.mismatches}}}};
}

std::string DeploymentMarkdown(const services::DeploymentSummary& s) {
  std::ostringstream md;
  char line[512];
  md << "\n## The deployment\n\n"
     << s.where << ". Planning rounds: " << s.rounds
     << "; without a KneeCommand: " << s.missing_commands
     << "; explicit fallbacks (no feasible plan): " << s.fallbacks
     << "; PlanResults missing at the decision: " << s.missing_results
     << ". Lockstep ticks that waited for the "
     << "tracker to receive the round's KneeCommand (stepped only once it had): " << s.waited_ticks
     << ".\n\n";
  md << "| over DDS, this machine | count | median [µs] | p99 [µs] | max [µs] "
        "|\n|---|---|---|---|---|\n";
  for (const auto& [name, l] :
       {std::pair{"StumbleEvent → KneeCommand (prediction, 10 workers, arbiter)",
                  s.event_to_command_us},
        std::pair{"SensorState → KneeTorque (lockstep tick)", s.tick_round_trip_us}}) {
    std::snprintf(line, sizeof line, "| %s | %d | %.0f | %.0f | %.0f |\n", name, l.count, l.median,
                  l.p99, l.max);
    md << line;
  }
  if (s.decisions_compared > 0) {
    md << "\nAgainst the in-process planner: " << s.decisions_equal << " / " << s.decisions_compared
       << " K̄h decided the same (feasibility, K̄p, k_p* within 1e-9; largest |Δk_p*| "
       << s.max_kp_difference << "); " << s.feasible_sets_equal << " / " << s.subproblems_compared
       << " subproblems with the same status and exact feasible set (largest interval-end "
          "difference "
       << s.max_interval_difference << "); " << s.trial_outcomes_equal << " / " << s.trials_compared
       << " trials of those K̄h with the same outcome and cause as simulated in process, "
       << s.landings_equal << " with the same heel strike.\n";
    for (const std::string& m : s.mismatches) md << "- " << m << "\n";
  }
  return md.str();
}

nlohmann::json RealTimeJson(const services::RealTimeStudy& study) {
  nlohmann::json rows = nlohmann::json::array();
  for (const services::RealTimeRow& r : study.rows) {
    nlohmann::json by_cause = nlohmann::json::object();
    for (const TrialCause c : kTrialCauses) by_cause[std::string(ToString(c))] = r.Count(c);
    rows.push_back({{"added_latency_ms", r.added_latency_ms},
                    {"trials", study.stumbles},
                    {"recovered", r.recovered},
                    {"causes", by_cause},
                    {"ticks_plan_not_applied", r.ticks_plan_not_applied},
                    {"requests_without_command", r.requests_without_command},
                    {"recovery_plans", r.recovery_plans},
                    {"without_command", r.without_command},
                    {"plan_applied_median_ms", r.plan_applied_median_ms},
                    {"plan_applied_max_ms", r.plan_applied_max_ms},
                    {"nominal_knee_recovered", study.nominal_recovered}});
  }
  return rows;
}

std::string RealTimeMarkdown(const services::RealTimeStudy& study) {
  if (study.rows.empty()) return {};
  std::string md =
      "\n## Real-time mode\n\nOne stumble per K̄h (" + std::to_string(study.stumbles) +
      "), k_h drawn in it; simulated time runs with the wall clock from the catch, the knee is "
      "nominal "
      "until the plan arrives and the added latency has passed. Nominal knee throughout: " +
      std::to_string(study.nominal_recovered) + " / " + std::to_string(study.stumbles) +
      " recover.\n\n"
      "Falls by cause: with the plan applied from the catch (planned), with a fallback command "
      "(nominal), "
      "or with the plan late or never applied (transport: the latency, a missing command, or ticks "
      "the "
      "tracker answered without the plan).\n\n"
      "| added latency [ms] | recovered | fell: planned / nominal / transport | with a recovery "
      "plan | without a "
      "KneeCommand | ticks without the plan asked for | plan applied after the catch, median [ms] "
      "| max [ms] "
      "|\n|---|---|---|---|---|---|---|---|\n";
  for (const services::RealTimeRow& r : study.rows) {
    char line[256];
    std::snprintf(line, sizeof line,
                  "| %d | %d / %d | %d / %d / %d | %d | %d | %d | %.1f | %.1f |\n",
                  r.added_latency_ms, r.recovered, study.stumbles,
                  r.Count(TrialCause::kFellPlanned), r.Count(TrialCause::kFellNominal),
                  r.Count(TrialCause::kTransport), r.recovery_plans, r.without_command,
                  r.ticks_plan_not_applied, r.plan_applied_median_ms, r.plan_applied_max_ms);
    md += line;
  }
  return md;
}

}  // namespace triprtd::experiment
