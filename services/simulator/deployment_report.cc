#include "deployment_report.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "triprtd/planner/planner.h"

namespace triprtd::services {

DeploymentSummary Summarise(const DdsExperimentLink& link, const experiment::ExperimentResult& result) {
  DeploymentSummary s;
  s.where = result.where;
  std::vector<double> latency;
  for (const auto& [key, round] : link.rounds()) {
    ++s.rounds;
    if (!round.command) {
      ++s.missing_commands;
      s.requests_without_command.push_back(round.request_id);
      continue;
    }
    latency.push_back(round.event_to_command_us);
    s.fallbacks += round.command->mode() != KNEE_RECOVERY;
    for (const auto& r : round.results) s.missing_results += !r;
  }
  s.event_to_command_us = StatsOf(latency);
  s.tick_round_trip_us = StatsOf(link.tick_round_trips_us());
  s.ticks = link.ticks();
  s.waited_ticks = link.waited_ticks();
  s.written = link.written();
  s.taken = link.taken();
  return s;
}

void CompareWithInProcess(const biped::BipedModel& model, const std::vector<experiment::StepLengthInputs>& steps,
                          const experiment::ExperimentSettings& settings, const DdsExperimentLink& link,
                          const experiment::ExperimentResult& result, DeploymentSummary* summary) {
  std::vector<stumble::StepLengthFit> fits;
  for (const auto& in : steps) fits.push_back(*in.fit);
  const reach::HeelStrikeReach reach(model, fits, settings.subintervals);
  experiment::ExperimentSettings exact_only = settings;
  exact_only.ipopt = false;
  const auto note = [&](const std::string& m) {
    if (summary->mismatches.size() < 10) summary->mismatches.push_back(m);
  };
  for (const experiment::KhResult& d : result.k_h) {
    const experiment::StepLengthInputs& in = steps[d.step];
    experiment::KhResult p;
    p.step = d.step;
    p.k_h_index = d.k_h_index;
    p.k_h = d.k_h;
    experiment::PlanInProcess(reach, in, in.fit->onset_state.q, exact_only, &p);
    ++summary->decisions_compared;
    const double dk = d.feasible && p.feasible ? std::abs(d.k_p - p.k_p) : 0.0;
    summary->max_kp_difference = std::max(summary->max_kp_difference, dk);
    const bool equal = d.feasible == p.feasible && (!d.feasible || (d.k_p_index == p.k_p_index && dk <= 1e-9));
    summary->decisions_equal += equal;
    std::ostringstream where;
    where << "step " << d.step << " K_h " << d.k_h_index;
    if (!equal) {
      std::ostringstream m;
      m << where.str() << ": deployment " << (d.feasible ? "feasible" : "infeasible") << " (K_p " << d.k_p_index
        << ", k_p " << d.k_p << "), in process " << (p.feasible ? "feasible" : "infeasible") << " (K_p "
        << p.k_p_index << ", k_p " << p.k_p << ")";
      note(m.str());
    }
    // The same trials in process: a deterministic deployment must simulate what they do.
    for (const experiment::Trial& t : equal && d.feasible ? d.trials : std::vector<experiment::Trial>{}) {
      const experiment::TrialRun here = experiment::TrialInProcess(model, in, t.k_h, d.k_p, d.k_h.mid(), settings.trial);
      ++summary->trials_compared;
      summary->trial_outcomes_equal += here.cause == t.cause;
      if (here.cause != t.cause) {
        note(where.str() + " k_h " + std::to_string(t.k_h) + ": deployment " + std::string(experiment::ToString(t.cause)) +
             " (" + t.failure + "), in process " + std::string(experiment::ToString(here.cause)) +
             (here.failure.empty() ? "" : " (" + here.failure + ")"));
      }
    }
    const auto rit = link.rounds().find({d.step, d.k_h_index});
    for (int i = 0; i < settings.subintervals; ++i) {
      ++summary->subproblems_compared;
      const std::optional<PlanResult>* wire =
          rit == link.rounds().end() || i >= static_cast<int>(rit->second.results.size()) ? nullptr
                                                                                          : &rit->second.results[i];
      const reach::HeelStrikeSet set = *reach.Compose(d.step, in.fit->onset_state.q, d.k_h,
                                                      reach::UniformSubinterval(i, settings.subintervals));
      std::vector<std::pair<double, double>> exact;
      planner::ConstraintPolytope xc = planner::PontryaginDifference(in.target->target, set.buffer);
      if (!xc.empty()) exact = planner::FeasibleIntervals(planner::Constraint(set, std::move(xc)));
      bool same = wire && *wire && d.exact_status[i] == p.exact_status[i] &&
                  (*wire)->feasible().size() == exact.size();
      if (same) {
        for (size_t j = 0; j < exact.size(); ++j) {
          const double e = std::max(std::abs((*wire)->feasible()[j].lo() - exact[j].first),
                                    std::abs((*wire)->feasible()[j].hi() - exact[j].second));
          summary->max_interval_difference = std::max(summary->max_interval_difference, e);
          same &= e <= 1e-9;
        }
      }
      summary->feasible_sets_equal += same;
      if (!same) note(where.str() + " K_p " + std::to_string(i) + ": status or feasible set differs");
    }
  }
}

nlohmann::json ToJson(const DeploymentSummary& s) {
  const auto stats = [](const LatencyStats& l) {
    return nlohmann::json{{"count", l.count}, {"median_us", l.median}, {"p99_us", l.p99}, {"max_us", l.max}};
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
            {"max_kp_difference", s.max_kp_difference},
            {"max_interval_end_difference", s.max_interval_difference},
            {"mismatches", s.mismatches}}}};
}

std::string ToMarkdown(const DeploymentSummary& s) {
  std::ostringstream md;
  char line[512];
  md << "\n## The deployment\n\n" << s.where << ". Planning rounds: " << s.rounds << "; without a KneeCommand: "
     << s.missing_commands << "; explicit fallbacks (no feasible plan): " << s.fallbacks
     << "; PlanResults missing at the decision: " << s.missing_results << ". Lockstep ticks that waited for the "
     << "tracker to receive the round's KneeCommand (stepped only once it had): " << s.waited_ticks << ".\n\n";
  md << "| over DDS, this machine | count | median [µs] | p99 [µs] | max [µs] |\n|---|---|---|---|---|\n";
  for (const auto& [name, l] : {std::pair{"StumbleEvent → KneeCommand (prediction, 10 workers, arbiter)", s.event_to_command_us},
                                std::pair{"SensorState → KneeTorque (lockstep tick)", s.tick_round_trip_us}}) {
    std::snprintf(line, sizeof line, "| %s | %d | %.0f | %.0f | %.0f |\n", name, l.count, l.median, l.p99, l.max);
    md << line;
  }
  if (s.decisions_compared > 0) {
    md << "\nAgainst the in-process planner: " << s.decisions_equal << " / " << s.decisions_compared
       << " K̄h decided the same (feasibility, K̄p, k_p* within 1e-9; largest |Δk_p*| " << s.max_kp_difference << "); "
       << s.feasible_sets_equal << " / " << s.subproblems_compared
       << " subproblems with the same status and exact feasible set (largest interval-end difference "
       << s.max_interval_difference << "); " << s.trial_outcomes_equal << " / " << s.trials_compared
       << " trials of those K̄h with the same outcome and cause as simulated in process.\n";
    for (const std::string& m : s.mismatches) md << "- " << m << "\n";
  }
  return md.str();
}

}  // namespace triprtd::services
