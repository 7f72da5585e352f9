#include "deployment_report.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "triprtd/common/check.h"
#include "triprtd/planner/planner.h"

namespace triprtd::services {

DeploymentSummary Summarise(const DdsExperimentLink& link,
                            const experiment::ExperimentResult& result) {
  DeploymentSummary s;
  s.where = result.where;
  std::vector<double> latency;
  // Every round counts (the robustness study's too, which are not kept); the kept ones — the
  // deterministic run's, one per K̄h — give the latencies and the fallbacks.
  s.rounds = link.planned_rounds();
  s.missing_commands = link.rounds_without_command();
  for (const auto& [key, round] : link.rounds()) {
    const std::optional<KneeCommand>& command = round.command;
    if (!command) {
      s.requests_without_command.push_back(round.request_id);
      continue;
    }
    latency.push_back(round.event_to_command_us);
    s.fallbacks += command->mode() != KNEE_RECOVERY;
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

void CompareWithInProcess(const biped::BipedModel& model,
                          const std::vector<experiment::StepLengthInputs>& steps,
                          const experiment::ExperimentSettings& settings,
                          const DdsExperimentLink& link, const experiment::ExperimentResult& result,
                          DeploymentSummary* summary) {
  std::vector<stumble::StepLengthFit> fits;
  fits.reserve(steps.size());
  for (const auto& in : steps) fits.push_back(*in.fit);
  const reach::HeelStrikeReach reach(model, fits, settings.subintervals);
  const planner::StepSafety safety = experiment::MakeStepSafety(model, steps, settings);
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
    experiment::PlanInProcess(reach, &safety, in, in.fit->onset_state.q, exact_only, &p);
    ++summary->decisions_compared;
    const double dk = d.feasible && p.feasible ? std::abs(d.k_p - p.k_p) : 0.0;
    summary->max_kp_difference = std::max(summary->max_kp_difference, dk);
    const bool equal =
        d.feasible == p.feasible && (!d.feasible || (d.k_p_index == p.k_p_index && dk <= 1e-9));
    summary->decisions_equal += equal;
    std::ostringstream where;
    where << "step " << d.step << " K_h " << d.k_h_index;
    if (!equal) {
      std::ostringstream m;
      m << where.str() << ": deployment " << (d.feasible ? "feasible" : "infeasible") << " (K_p "
        << d.k_p_index << ", k_p " << d.k_p << "), in process "
        << (p.feasible ? "feasible" : "infeasible") << " (K_p " << p.k_p_index << ", k_p " << p.k_p
        << ")";
      note(m.str());
    }
    // The same trials in process: a deterministic deployment must simulate what they do.
    for (const experiment::Trial& t :
         equal&& d.feasible ? d.trials : std::vector<experiment::Trial>{}) {
      const experiment::TrialRun here =
          experiment::TrialInProcess(model, in, t.k_h, d.k_p, d.k_h.mid(), settings.trial);
      ++summary->trials_compared;
      summary->trial_outcomes_equal += here.cause == t.cause;
      const bool same_landing =
          here.landing.has_value() == t.landing.has_value() &&
          (!here.landing || !t.landing || (t.landing->point - *here.landing).norm() <= 1e-9);
      summary->landings_equal += same_landing;
      if (!same_landing)
        note(where.str() + " k_h " + std::to_string(t.k_h) +
             ": the heel strike differs from the in-process one");
      if (here.cause != t.cause) {
        note(where.str() + " k_h " + std::to_string(t.k_h) + ": deployment " +
             std::string(experiment::ToString(t.cause)) + " (" + t.failure + "), in process " +
             std::string(experiment::ToString(here.cause)) +
             (here.failure.empty() ? "" : " (" + here.failure + ")"));
      }
    }
    const auto rit = link.rounds().find({d.step, d.k_h_index});
    for (int i = 0; i < settings.subintervals; ++i) {
      ++summary->subproblems_compared;
      const std::optional<PlanResult>* wire =
          rit == link.rounds().end() || i >= static_cast<int>(rit->second.results.size())
              ? nullptr
              : &rit->second.results[i];
      const reach::Subinterval kp = reach::UniformSubinterval(i, settings.subintervals);
      const reach::HeelStrikeSet set =
          ValueOrThrow(reach.Compose(d.step, in.fit->onset_state.q, d.k_h, kp),
                       "the in-process comparison's reachable set");
      std::optional<planner::SafetyRows> rows;
      if (settings.safety.any()) {
        rows = ValueOrThrow(safety.Rows(d.step, in.fit->onset_state.q, d.k_h, kp, settings.safety),
                            "the in-process comparison's step-safety constraints");
      }
      std::vector<std::pair<double, double>> exact;
      planner::ConstraintPolytope xc = planner::PontryaginDifference(in.target->target, set.buffer);
      if (!xc.empty()) {
        const planner::FeasibleSet feasible = planner::FeasibleIntervals(
            planner::Constraint(set, std::move(xc), rows ? &*rows : nullptr));
        exact.assign(feasible.begin(), feasible.end());
      }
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
      if (!same)
        note(where.str() + " K_p " + std::to_string(i) + ": status or feasible set differs");
    }
  }
}

}  // namespace triprtd::services
