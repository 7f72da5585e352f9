#include "triprtd/experiment/experiment.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>
#include <sstream>

#include <nlohmann/json.hpp>

#include "triprtd/biped/phase.h"
#include "triprtd/common/check.h"
#include "triprtd/common/rng.h"

namespace triprtd::experiment {
namespace {

using Clock = std::chrono::steady_clock;

double MicrosSince(Clock::time_point start) {
  return std::chrono::duration<double, std::micro>(Clock::now() - start).count();
}

bool Recovers(const biped::BipedModel& model, const StepLengthInputs& in, double k_h, double k_p,
              double k_h_model, const stumble::StumbleRunSettings& run, std::string* failure) {
  const stumble::StumbleOutcome o = stumble::SimulateStumble(
      model, *in.gait, in.toe_catch, TripRtdStumble(in, k_h, k_h_model, k_p), run);
  if (failure) *failure = o.failure;
  return o.recovered;
}

}  // namespace

std::string_view ToString(TrialCause cause) {
  switch (cause) {
    case TrialCause::kRecovered: return "recovered";
    case TrialCause::kFellPlanned: return "fell_planned";
    case TrialCause::kFellNominal: return "fell_nominal_or_fallback";
    case TrialCause::kTransport: return "transport";
  }
  return "?";
}

stumble::StumbleSpec TripRtdStumble(const StepLengthInputs& in, double k_h, double k_h_model, double k_p) {
  return tracking::TrackedKneeStumble(*in.fit, *in.gait, k_h, k_h_model, k_p, in.knee);
}

TrialRun TrialInProcess(const biped::BipedModel& model, const StepLengthInputs& in, double k_h, double k_p,
                        double k_h_model, const stumble::StumbleRunSettings& run) {
  TrialRun out;
  out.cause = Recovers(model, in, k_h, k_p, k_h_model, run, &out.failure) ? TrialCause::kRecovered
                                                                         : TrialCause::kFellPlanned;
  if (out.recovered()) out.failure.clear();
  return out;
}

namespace {

}  // namespace

Stats StatsOf(std::vector<double> v) {
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.count = static_cast<int>(v.size());
  s.mean = std::accumulate(v.begin(), v.end(), 0.0) / v.size();
  s.median = v[v.size() / 2];
  s.p99 = v[static_cast<size_t>(0.99 * (v.size() - 1))];
  s.max = v.back();
  return s;
}

void ExperimentSettings::Validate() const {
  TRIPRTD_THROW_UNLESS(subintervals >= 1, "ExperimentSettings.subintervals must be >= 1");
  TRIPRTD_THROW_UNLESS(sampled_k_h >= 1, "ExperimentSettings.sampled_k_h must be >= 1");
  TRIPRTD_THROW_UNLESS(audit_k_h >= 2, "ExperimentSettings.audit_k_h must be >= 2 (both ends)");
  TRIPRTD_THROW_UNLESS(oracle_grid == 0 || oracle_grid >= 2, "ExperimentSettings.oracle_grid must be 0 or >= 2");
}

void PlanInProcess(const reach::HeelStrikeReach& reach, const StepLengthInputs& in, const biped::Vec5& q0,
                   const ExperimentSettings& settings, KhResult* r_out) {
  KhResult& r = *r_out;
  const planner::ExactSolver exact;
  const planner::IpoptSolver ipopt(settings.ipopt_settings);
  const int n = settings.subintervals;
  const int s = r.step;
  // The 10 subproblems one after another, as the paper did.
  for (int ip = 0; ip < n; ++ip) {
    const reach::Subinterval kp = reach::UniformSubinterval(ip, n);
    auto t0 = Clock::now();
    const reach::HeelStrikeSet set = *reach.Compose(s, q0, r.k_h, kp);
    const planner::PlanResult e = planner::PlanSubproblem(set, in.target->target, planner::Cost::Zero(), exact);
    r.exact_us.push_back(MicrosSince(t0));
    r.exact_status.push_back(e.status);
    if (e.feasible() && !r.feasible) {
      r.feasible = true;
      r.k_p_index = ip;
      r.k_p = e.k_p;
      r.margin = e.margin;
    }
    if (settings.ipopt) {
      t0 = Clock::now();
      const reach::HeelStrikeSet set2 = *reach.Compose(s, q0, r.k_h, kp);
      const planner::PlanResult i = planner::PlanSubproblem(set2, in.target->target, planner::Cost::Zero(), ipopt);
      r.ipopt_us.push_back(MicrosSince(t0));
      r.ipopt_status.push_back(i.status);
      r.ipopt_deadlines += i.status == planner::PlanStatus::kDeadline;
      if (i.feasible()) {
        const planner::Constraint c(set, planner::PontryaginDifference(in.target->target, set.buffer));
        bool inside = false;
        for (const auto& [lo, hi] : planner::FeasibleIntervals(c)) inside |= i.k_p >= lo && i.k_p <= hi;
        r.ipopt_outside_exact += !inside;
      } else if (e.feasible() && i.status != planner::PlanStatus::kDeadline) {
        ++r.ipopt_missed;
      }
    }
  }
  r.exact_total_us = std::accumulate(r.exact_us.begin(), r.exact_us.end(), 0.0);
  r.ipopt_total_us = std::accumulate(r.ipopt_us.begin(), r.ipopt_us.end(), 0.0);
}

ExperimentResult RunExperiment(const biped::BipedModel& model,
                               const std::vector<StepLengthInputs>& steps,
                               const ExperimentSettings& settings,
                               const std::function<void(int, int)>& progress,
                               const ExperimentBackends& backends) {
  settings.Validate();
  const auto start = Clock::now();
  std::vector<stumble::StepLengthFit> fits;
  for (const StepLengthInputs& s : steps) {
    TRIPRTD_THROW_UNLESS(s.gait && s.fit && s.target, "RunExperiment: a step length lacks its inputs");
    fits.push_back(*s.fit);
  }
  const reach::HeelStrikeReach reach(model, fits, settings.subintervals);
  Rng rng = MakeRng(settings.seed, 0);
  const int n = settings.subintervals;
  ExperimentResult out;
  out.where = backends.where;
  // In process the planned knee is applied exactly: a fall is the plan's.
  const auto run_trial = [&](const StepLengthInputs& in, int step, double k_p, double k_h_model, Trial* t) {
    const TrialRun run = backends.trial ? backends.trial(in, step, t->k_h, k_p, k_h_model)
                                        : TrialInProcess(model, in, t->k_h, k_p, k_h_model, settings.trial);
    t->cause = run.cause;
    t->trip_rtd_recovered = run.recovered();
    t->failure = run.recovered() ? std::string() : run.failure;
  };
  int done = 0;
  for (int s = 0; s < static_cast<int>(steps.size()); ++s) {
    const StepLengthInputs& in = steps[s];
    if (!settings.only_steps.empty() &&
        std::find(settings.only_steps.begin(), settings.only_steps.end(), s) == settings.only_steps.end()) {
      continue;
    }
    for (int ih = 0; ih < n; ++ih) {
      if (!settings.only_k_h.empty() &&
          std::find(settings.only_k_h.begin(), settings.only_k_h.end(), ih) == settings.only_k_h.end()) {
        continue;
      }
      KhResult r;
      r.step = s;
      r.k_h_index = ih;
      r.step_length = in.fit->step_length;
      r.k_h = reach::UniformSubinterval(ih, n);
      const biped::Vec5& q0 = in.fit->onset_state.q;
      if (backends.plan) {
        backends.plan(in, q0, &r);
      } else {
        PlanInProcess(reach, in, q0, settings, &r);
      }

      // Sampled k_h (the paper's 3) with TRIP-RTD and the nominal knee, and the audit.
      std::vector<double> sampled;
      for (int m = 0; m < settings.sampled_k_h; ++m) sampled.push_back(UniformScalar(&rng, r.k_h.lo, r.k_h.hi));
      if (r.feasible) {
        for (double k_h : sampled) {
          Trial t;
          t.k_h = k_h;
          run_trial(in, s, r.k_p, r.k_h.mid(), &t);
          t.nominal_recovered = stumble::SimulateStumble(model, *in.gait, in.toe_catch,
                                                         stumble::StumbleSpec::Nominal(k_h), settings.trial)
                                    .recovered;
          r.trials.push_back(t);
        }
        for (int m = 0; m < settings.audit_k_h; ++m) {
          Trial t;
          t.audit = true;
          t.k_h = r.k_h.lo + (r.k_h.hi - r.k_h.lo) * m / (settings.audit_k_h - 1);
          run_trial(in, s, r.k_p, r.k_h.mid(), &t);
          r.trials.push_back(t);
        }
        for (const Trial& t : r.trials) r.unsound |= t.cause == TrialCause::kFellPlanned;
      }
      // Oracle: does some k_p on a grid recover every sampled k_h?
      for (int g = 0; g < settings.oracle_grid && !r.oracle_feasible; ++g) {
        const double k_p = static_cast<double>(g) / (settings.oracle_grid - 1);
        bool all = true;
        for (double k_h : sampled) {
          if (!(all = Recovers(model, in, k_h, k_p, r.k_h.mid(), settings.trial, nullptr))) break;
        }
        r.oracle_feasible = all;
      }
      out.k_h.push_back(std::move(r));
      if (progress) {
        const int total = settings.only_steps.empty() ? static_cast<int>(steps.size()) : static_cast<int>(settings.only_steps.size());
        const int per_step = settings.only_k_h.empty() ? n : static_cast<int>(settings.only_k_h.size());
        progress(++done, total * per_step);
      }
    }
  }
  out.wall_time = std::chrono::duration<double>(Clock::now() - start).count();
  return out;
}

namespace {

struct Totals {
  int k_h = 0, feasible = 0, oracle = 0, certified_and_oracle = 0, trials = 0, rtd = 0, nominal = 0;
  int audits = 0, audit_ok = 0, unsound = 0, ipopt_outside = 0, ipopt_missed = 0, deadlines = 0;
  std::map<TrialCause, int> causes;  ///< every TRIP-RTD trial, sampled and audit
  Stats exact_sub, ipopt_sub, exact_kh, ipopt_kh;
};

Totals Summarise(const ExperimentResult& result) {
  Totals t;
  std::vector<double> es, is, ek, ik;
  for (const KhResult& r : result.k_h) {
    ++t.k_h;
    t.feasible += r.feasible;
    t.oracle += r.oracle_feasible;
    t.certified_and_oracle += r.feasible && r.oracle_feasible;
    t.unsound += r.unsound;
    t.ipopt_outside += r.ipopt_outside_exact;
    t.ipopt_missed += r.ipopt_missed;
    t.deadlines += r.ipopt_deadlines;
    for (const Trial& tr : r.trials) {
      ++t.causes[tr.cause];
      if (tr.audit) {
        ++t.audits;
        t.audit_ok += tr.trip_rtd_recovered;
      } else {
        ++t.trials;
        t.rtd += tr.trip_rtd_recovered;
        t.nominal += tr.nominal_recovered;
      }
    }
    es.insert(es.end(), r.exact_us.begin(), r.exact_us.end());
    is.insert(is.end(), r.ipopt_us.begin(), r.ipopt_us.end());
    ek.push_back(r.exact_total_us);
    if (!r.ipopt_us.empty()) ik.push_back(r.ipopt_total_us);
  }
  t.exact_sub = StatsOf(es);
  t.ipopt_sub = StatsOf(is);
  t.exact_kh = StatsOf(ek);
  t.ipopt_kh = StatsOf(ik);
  return t;
}

nlohmann::json StatsJson(const Stats& s) {
  return {{"count", s.count}, {"mean_us", s.mean}, {"median_us", s.median}, {"p99_us", s.p99}, {"max_us", s.max}};
}

}  // namespace

std::string ReportJson(const ExperimentResult& result, const ExperimentSettings& settings) {
  const Totals t = Summarise(result);
  nlohmann::json per = nlohmann::json::array();
  for (const KhResult& r : result.k_h) {
    nlohmann::json trials = nlohmann::json::array();
    for (const Trial& tr : r.trials) {
      trials.push_back({{"k_h", tr.k_h}, {"audit", tr.audit}, {"trip_rtd_recovered", tr.trip_rtd_recovered},
                        {"cause", ToString(tr.cause)}, {"nominal_recovered", tr.nominal_recovered},
                        {"failure", tr.failure}});
    }
    per.push_back({{"step_length", r.step_length}, {"k_h", {r.k_h.lo, r.k_h.hi}}, {"feasible", r.feasible},
                   {"k_p", r.k_p}, {"k_p_subinterval", r.k_p_index}, {"margin", r.margin},
                   {"unsound", r.unsound}, {"oracle_feasible", r.oracle_feasible},
                   {"exact_total_us", r.exact_total_us}, {"ipopt_total_us", r.ipopt_total_us},
                   {"trials", trials}});
  }
  nlohmann::json causes = nlohmann::json::object();
  for (const TrialCause c : kTrialCauses) causes[std::string(ToString(c))] = t.causes.contains(c) ? t.causes.at(c) : 0;
  const nlohmann::json j = {
      {"settings", {{"subintervals", settings.subintervals}, {"sampled_k_h", settings.sampled_k_h},
                    {"audit_k_h", settings.audit_k_h}, {"oracle_grid", settings.oracle_grid},
                    {"ipopt_deadline_s", settings.ipopt_settings.deadline}, {"seed", settings.seed}}},
      {"feasible_k_h", t.feasible}, {"k_h_subintervals", t.k_h}, {"trials", t.trials},
      {"trip_rtd_successes", t.rtd}, {"nominal_successes", t.nominal}, {"audit_trials", t.audits},
      {"audit_successes", t.audit_ok}, {"unsound_plans", t.unsound}, {"trial_causes", causes},
      {"oracle_feasible_k_h", t.oracle},
      {"certified_over_oracle", t.oracle ? static_cast<double>(t.certified_and_oracle) / t.oracle : 0.0},
      {"ipopt_outside_exact", t.ipopt_outside}, {"ipopt_infeasible_where_exact_feasible", t.ipopt_missed},
      {"ipopt_deadlines", t.deadlines},
      {"planning_time", {{"exact_per_subproblem", StatsJson(t.exact_sub)}, {"ipopt_per_subproblem", StatsJson(t.ipopt_sub)},
                         {"exact_per_k_h", StatsJson(t.exact_kh)}, {"ipopt_per_k_h", StatsJson(t.ipopt_kh)}}},
      {"paper", {{"feasible_k_h", 71}, {"trials", 213}, {"trip_rtd_success_rate", 1.0},
                 {"nominal_success_rate", 0.0}, {"planning_time_bound_ms", 101}}},
      {"wall_time_s", result.wall_time}, {"where", result.where},
      {"per_k_h", per}};
  return j.dump(1) + "\n";
}

std::string ReportMarkdown(const ExperimentResult& result, const ExperimentSettings& settings) {
  const Totals t = Summarise(result);
  std::ostringstream md;
  char line[512];
  md << "# TRIP-RTD experiment (" << result.where << ")\n\n"
     << "Protocol: " << result.k_h.size() / std::max(1, settings.subintervals) << " step lengths × "
     << settings.subintervals << " K̄h, " << settings.subintervals << " K̄p subproblems each solved in "
     << "sequence (exact path; Ipopt beside it), " << settings.sampled_k_h << " sampled k_h per feasible "
     << "K̄h against the nominal knee, an audit of " << settings.audit_k_h << " k_h (ends included), and an "
     << "oracle over " << settings.oracle_grid << " k_p. The human is the stumble library's simulated "
     << "human recovering toward k_h; the prosthetic knee tracks q̃_p(τ; k_p*) through θ (eq. 8).\n\n"
     << "| | ours | the paper |\n|---|---|---|\n";
  std::snprintf(line, sizeof line, "| feasible K̄h | %d / %d | 71 / 100 |\n", t.feasible, t.k_h);
  md << line;
  std::snprintf(line, sizeof line, "| trials (sampled k_h) | %d | 213 |\n", t.trials);
  md << line;
  std::snprintf(line, sizeof line, "| TRIP-RTD successes | %d (%.1f %%) | 100 %% |\n", t.rtd, t.trials ? 100.0 * t.rtd / t.trials : 0.0);
  md << line;
  std::snprintf(line, sizeof line, "| nominal-knee successes | %d (%.1f %%) | 0 %% |\n", t.nominal, t.trials ? 100.0 * t.nominal / t.trials : 0.0);
  md << line;
  std::snprintf(line, sizeof line, "| audit trials / successes | %d / %d | — |\n", t.audits, t.audit_ok);
  md << line;
  const auto count = [&](TrialCause c) { return t.causes.contains(c) ? t.causes.at(c) : 0; };
  std::snprintf(line, sizeof line,
                "| TRIP-RTD trials (sampled + audit) by cause: recovered / fell, planned knee on time / fell, nominal "
                "or fallback / transport (plan late or not applied) | %d / %d / %d / %d | — |\n",
                count(TrialCause::kRecovered), count(TrialCause::kFellPlanned), count(TrialCause::kFellNominal),
                count(TrialCause::kTransport));
  md << line;
  std::snprintf(line, sizeof line,
                "| **unsound plans** (feasible, some k_h fell with the planned knee applied on time) | **%d** | 0 |\n",
                t.unsound);
  md << line;
  std::snprintf(line, sizeof line, "| oracle-feasible K̄h; certified / oracle | %d; %.2f | — |\n", t.oracle,
                t.oracle ? static_cast<double>(t.certified_and_oracle) / t.oracle : 0.0);
  md << line;
  std::snprintf(line, sizeof line, "| Ipopt outside the exact set / infeasible where exact is not / deadlines | %d / %d / %d | — |\n",
                t.ipopt_outside, t.ipopt_missed, t.deadlines);
  md << line;
  md << "\nPlanning time (reach + X_C + solve), this machine:\n\n| | mean | median | p99 | max |\n|---|---|---|---|---|\n";
  for (const auto& [name, s] : {std::pair{"exact, per subproblem [µs]", t.exact_sub}, std::pair{"exact, per K̄h (10 in sequence) [µs]", t.exact_kh},
                                std::pair{"Ipopt, per subproblem [µs]", t.ipopt_sub}, std::pair{"Ipopt, per K̄h [µs]", t.ipopt_kh}}) {
    if (s.count == 0) {
      md << "| " << name << " | not run | | | |\n";
      continue;
    }
    std::snprintf(line, sizeof line, "| %s | %.0f | %.0f | %.0f | %.0f |\n", name, s.mean, s.median, s.p99, s.max);
    md << line;
  }
  md << "\nTrials that did not recover (step length, K̄h, k_p*, k_h, cause and why; only fell_planned is unsound):\n\n";
  for (const KhResult& r : result.k_h) {
    for (const Trial& tr : r.trials) {
      if (tr.trip_rtd_recovered) continue;
      std::snprintf(line, sizeof line, "- %.4f m, [%.1f, %.1f], k_p* %.3f: k_h %.3f%s — %s: %s\n", r.step_length,
                    r.k_h.lo, r.k_h.hi, r.k_p, tr.k_h, tr.audit ? " (audit)" : "", std::string(ToString(tr.cause)).c_str(),
                    tr.failure.c_str());
      md << line;
    }
  }
  std::snprintf(line, sizeof line, "\nWall time %.1f s.\n", result.wall_time);
  md << line;
  return md.str();
}

}  // namespace triprtd::experiment
