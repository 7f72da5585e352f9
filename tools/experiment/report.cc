#include "report.h"

#include <algorithm>
#include <cstdio>
#include <sstream>

namespace triprtd::experiment {
namespace {

nlohmann::json StatsJson(const Stats& s) {
  return {{"count", s.count},
          {"mean_us", s.mean},
          {"median_us", s.median},
          {"p99_us", s.p99},
          {"max_us", s.max}};
}

}  // namespace

nlohmann::json LandingJson(const std::optional<Landing>& l) {
  if (!l) return nullptr;
  return {{"point", {l->point.x(), l->point.y()}},
          {"planned", {l->planned.x(), l->planned.y()}},
          {"target_distance", l->target_distance},
          {"reach_distance", l->reach_distance}};
}

nlohmann::json ReportJson(const ExperimentResult& result, const ExperimentSettings& settings) {
  const ExperimentSummary t = Summarise(result);
  nlohmann::json per = nlohmann::json::array();
  for (const KhResult& r : result.k_h) {
    nlohmann::json trials = nlohmann::json::array();
    for (const Trial& tr : r.trials) {
      trials.push_back({{"k_h", tr.k_h},
                        {"audit", tr.audit},
                        {"trip_rtd_recovered", tr.trip_rtd_recovered},
                        {"cause", ToString(tr.cause)},
                        {"nominal_recovered", tr.nominal_recovered},
                        {"failure", tr.failure},
                        {"landing", LandingJson(tr.landing)}});
    }
    per.push_back({{"step_length", r.step_length},
                   {"k_h", {r.k_h.lo, r.k_h.hi}},
                   {"feasible", r.feasible},
                   {"k_p", r.k_p},
                   {"k_p_subinterval", r.k_p_index},
                   {"margin", r.margin},
                   {"unsound", r.unsound},
                   {"oracle_feasible", r.oracle_feasible},
                   {"exact_total_us", r.exact_total_us},
                   {"ipopt_total_us", r.ipopt_total_us},
                   {"trials", trials}});
  }
  nlohmann::json causes = nlohmann::json::object();
  for (const TrialCause c : kTrialCauses) causes[std::string(ToString(c))] = t.Count(c);
  return {{"settings",
           {{"subintervals", settings.subintervals},
            {"sampled_k_h", settings.sampled_k_h},
            {"audit_k_h", settings.audit_k_h},
            {"oracle_grid", settings.oracle_grid},
            {"ipopt_deadline_s", settings.ipopt_settings.deadline},
            {"seed", settings.seed},
            {"safety",
             {{"knee_limits", settings.safety.knee_limits},
              {"ground_clearance", settings.safety.ground_clearance},
              {"obstacle_clearance", settings.safety.obstacle_clearance},
              {"knee_slices", settings.step_safety.knee_slices},
              {"clearance_slices", settings.step_safety.clearance_slices},
              {"clearance_end_tau", settings.step_safety.clearance_end}}}}},
          {"feasible_k_h", t.feasible},
          {"k_h_subintervals", t.k_h},
          {"trials", t.trials},
          {"trip_rtd_successes", t.rtd},
          {"nominal_successes", t.nominal},
          {"audit_trials", t.audits},
          {"audit_successes", t.audit_ok},
          {"unsound_plans", t.unsound},
          {"trial_causes", causes},
          {"landing",
           {{"trials", t.landing.trials},
            {"in_reach_at_plan", t.landing.in_reach},
            {"in_target", t.landing.in_target},
            {"max_outside_reach_at_plan", t.landing.max_outside_reach},
            {"max_outside_target", t.landing.max_outside_target},
            {"fell_planned_in_target", t.landing.fell_in_target},
            {"fell_planned_outside_target", t.landing.fell_outside_target},
            {"error_x_m",
             {{"median", t.landing.error_x.median},
              {"p99", t.landing.error_x.p99},
              {"max", t.landing.error_x.max}}},
            {"error_y_m_per_tau",
             {{"median", t.landing.error_y.median},
              {"p99", t.landing.error_y.p99},
              {"max", t.landing.error_y.max}}}}},
          {"step_safety",
           {{"feasible_k_h_heel_strike_only", t.feasible_heel_strike_only},
            {"subproblems", t.subproblems},
            {"knee_limits_active", t.knee_active},
            {"clearance_active", t.clearance_active},
            {"envelope_refusals", t.envelope_refusals}}},
          {"oracle_feasible_k_h", t.oracle},
          {"certified_over_oracle", t.CertifiedOverOracle()},
          {"ipopt_outside_exact", t.ipopt_outside},
          {"ipopt_infeasible_where_exact_feasible", t.ipopt_missed},
          {"ipopt_deadlines", t.deadlines},
          {"planning_time",
           {{"exact_per_subproblem", StatsJson(t.exact_sub)},
            {"ipopt_per_subproblem", StatsJson(t.ipopt_sub)},
            {"exact_per_k_h", StatsJson(t.exact_kh)},
            {"ipopt_per_k_h", StatsJson(t.ipopt_kh)}}},
          {"paper",
           {{"feasible_k_h", 71},
            {"trials", 213},
            {"trip_rtd_success_rate", 1.0},
            {"nominal_success_rate", 0.0},
            {"planning_time_bound_ms", 101}}},
          {"wall_time_s", result.wall_time},
          {"where", result.where},
          {"per_k_h", per}};
}

std::string ReportMarkdown(const ExperimentResult& result, const ExperimentSettings& settings) {
  const ExperimentSummary t = Summarise(result);
  std::ostringstream md;
  char line[512];
  md << "# TRIP-RTD experiment (" << result.where << ")\n\n"
     << "Protocol: " << result.k_h.size() / std::max(1, settings.subintervals) << " step lengths × "
     << settings.subintervals << " K̄h, " << settings.subintervals
     << " K̄p subproblems each solved in "
     << "sequence (exact path; Ipopt beside it), " << settings.sampled_k_h
     << " sampled k_h per feasible "
     << "K̄h against the nominal knee, an audit of " << settings.audit_k_h
     << " k_h (ends included), and an "
     << "oracle over " << settings.oracle_grid
     << " k_p. The human is the stumble library's simulated "
     << "human recovering toward k_h; the prosthetic knee tracks q̃_p(τ; k_p*) through θ (eq. "
        "8).\n\n"
     << "| | ours | the paper |\n|---|---|---|\n";
  std::snprintf(line, sizeof line, "| feasible K̄h | %d / %d | 71 / 100 |\n", t.feasible, t.k_h);
  md << line;
  std::snprintf(line, sizeof line, "| trials (sampled k_h) | %d | 213 |\n", t.trials);
  md << line;
  std::snprintf(line, sizeof line, "| TRIP-RTD successes | %d (%.1f %%) | 100 %% |\n", t.rtd,
                t.trials ? 100.0 * t.rtd / t.trials : 0.0);
  md << line;
  std::snprintf(line, sizeof line, "| nominal-knee successes | %d (%.1f %%) | 0 %% |\n", t.nominal,
                t.trials ? 100.0 * t.nominal / t.trials : 0.0);
  md << line;
  std::snprintf(line, sizeof line, "| audit trials / successes | %d / %d | — |\n", t.audits,
                t.audit_ok);
  md << line;
  const auto count = [&](TrialCause c) { return t.Count(c); };
  std::snprintf(line, sizeof line,
                "| TRIP-RTD trials (sampled + audit) by cause: recovered / fell, planned knee on "
                "time / fell, nominal "
                "or fallback / transport (plan late or not applied) | %d / %d / %d / %d | — |\n",
                count(TrialCause::kRecovered), count(TrialCause::kFellPlanned),
                count(TrialCause::kFellNominal), count(TrialCause::kTransport));
  md << line;
  std::snprintf(line, sizeof line,
                "| **unsound plans** (feasible, some k_h fell with the planned knee applied on "
                "time) | **%d** | 0 |\n",
                t.unsound);
  md << line;
  std::snprintf(line, sizeof line, "| oracle-feasible K̄h; certified / oracle | %d; %.2f | — |\n",
                t.oracle, t.CertifiedOverOracle());
  md << line;
  std::snprintf(line, sizeof line,
                "| Ipopt outside the exact set / infeasible where exact is not / deadlines | %d / "
                "%d / %d | — |\n",
                t.ipopt_outside, t.ipopt_missed, t.deadlines);
  md << line;
  if (settings.safety.any()) {
    md << "\nSafety over the whole step (in process; planner/step_safety.h: the knee inside the "
          "tracker's envelope for every τ and k_h ∈ K̄h, the swing foot above the ground"
       << (settings.safety.obstacle_clearance ? " and the obstacle's top" : "") << " over "
       << settings.step_safety.clearance_slices << " τ-slices of [0.5, "
       << settings.step_safety.clearance_end << "], the knee over "
       << settings.step_safety.knee_slices << " of [0, 1]):\n\n| | |\n|---|---|\n";
    std::snprintf(line, sizeof line,
                  "| feasible K̄h with them / on the heel strike alone | %d / %d of %d |\n",
                  t.feasible, t.feasible_heel_strike_only, t.k_h);
    md << line;
    std::snprintf(line, sizeof line,
                  "| subproblems where the knee limits / the clearance removed k_p | %d / %d of %d "
                  "|\n",
                  t.knee_active, t.clearance_active, t.subproblems);
    md << line;
    std::snprintf(line, sizeof line,
                  "| planned knees the tracker's envelope refused (as commanded, and anchored at "
                  "the onset) | %d |\n",
                  t.envelope_refusals);
    md << line;
  }
  md << "\nPlanning time (reach + X_C + solve), this machine:\n\n| | mean | median | p99 | max "
        "|\n|---|---|---|---|---|\n";
  for (const auto& [name, s] : {std::pair{"exact, per subproblem [µs]", t.exact_sub},
                                std::pair{"exact, per K̄h (10 in sequence) [µs]", t.exact_kh},
                                std::pair{"Ipopt, per subproblem [µs]", t.ipopt_sub},
                                std::pair{"Ipopt, per K̄h [µs]", t.ipopt_kh}}) {
    if (s.count == 0) {
      md << "| " << name << " | not run | | | |\n";
      continue;
    }
    std::snprintf(line, sizeof line, "| %s | %.0f | %.0f | %.0f | %.0f |\n", name, s.mean, s.median,
                  s.p99, s.max);
    md << line;
  }
  const LandingSummary& l = t.landing;
  const auto percent = [&](int n) { return l.trials > 0 ? 100.0 * n / l.trials : 0.0; };
  md << "\n## Where the trials land\n\n"
     << "The guarantee is about the desired trajectory: at k_p* its heel strike lies in "
        "X_R(k_p*; K̄h) ⊂ X_T for every k_h of K̄h. A trial tracks it with a sampled-data knee "
        "controller (tracking error) and a human who is the library's simulated human, not the "
        "fit (fit error), so its heel strike — in X_T's coordinates (p_sw,x − p_com,x, v_com,x "
        "per unit τ, τ timed by the trial's own catch and strike) — can lie elsewhere. "
        "Distances are signed (< 0 inside), Euclidean in that plane.\n\n"
     << "| TRIP-RTD trials with a heel strike | in X_R(k_p*; K̄h) | in X_T | largest distance "
        "outside X_R / X_T | fell_planned inside / outside X_T |\n|---|---|---|---|---|\n";
  std::snprintf(line, sizeof line, "| %d | %d (%.1f %%) | %d (%.1f %%) | %.4f / %.4f | %d / %d |\n",
                l.trials, l.in_reach, percent(l.in_reach), l.in_target, percent(l.in_target),
                l.max_outside_reach, l.max_outside_target, l.fell_in_target, l.fell_outside_target);
  md << line;
  char paragraph[1536];
  std::snprintf(
      paragraph, sizeof paragraph,
      "\nThe trial's heel strike against the desired trajectory's (the fit at the trial's "
      "k_h and k_p*, the point X_R encloses): |Δ(p_sw,x − p_com,x)| median %.4f m, p99 "
      "%.4f, max %.4f; |Δv_com,x per unit τ| median %.4f m, p99 %.4f, max %.4f. "
      "X_R(k_p*; K̄h) is as thin as the fit's spread over K̄h, so an error of this size "
      "puts a landing outside it. X_T's samples are fit states too (targetset/target_set.h), "
      "so a landing outside X_T by less than the fits' heel-strike error (fits.md) says more "
      "about the fit than about X_T; the trial's cause (the walk on) is the verdict. Fig. 2b "
      "draws both point sets for one K̄h.\n",
      l.error_x.median, l.error_x.p99, l.error_x.max, l.error_y.median, l.error_y.p99,
      l.error_y.max);
  md << paragraph;
  md << "\nTrials that did not recover (step length, K̄h, k_p*, k_h, cause and why; only "
        "fell_planned is unsound):\n\n";
  for (const KhResult& r : result.k_h) {
    for (const Trial& tr : r.trials) {
      if (tr.trip_rtd_recovered) continue;
      std::snprintf(line, sizeof line, "- %.4f m, [%.1f, %.1f], k_p* %.3f: k_h %.3f%s — %s: %s\n",
                    r.step_length, r.k_h.lo, r.k_h.hi, r.k_p, tr.k_h, tr.audit ? " (audit)" : "",
                    std::string(ToString(tr.cause)).c_str(), tr.failure.c_str());
      md << line;
    }
  }
  std::snprintf(line, sizeof line, "\nWall time %.1f s.\n", result.wall_time);
  md << line;
  return md.str();
}

}  // namespace triprtd::experiment
