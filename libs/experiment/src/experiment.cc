#include "triprtd/experiment/experiment.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <numeric>

#include "triprtd/biped/phase.h"
#include "triprtd/common/check.h"
#include "triprtd/common/rng.h"
#include "triprtd/tracking/knee_trajectory.h"

namespace triprtd::experiment {
namespace {

using Clock = std::chrono::steady_clock;

double MicrosSince(Clock::time_point start) {
  return std::chrono::duration<double, std::micro>(Clock::now() - start).count();
}

stumble::StumbleOutcome SimulateTripRtd(const biped::BipedModel& model, const StepLengthInputs& in,
                                        double k_h, double k_p, double k_h_model,
                                        const stumble::StumbleRunSettings& run) {
  return stumble::SimulateStumble(model, *in.gait, in.toe_catch,
                                  TripRtdStumble(in, k_h, k_h_model, k_p), run);
}

bool Recovers(const biped::BipedModel& model, const StepLengthInputs& in, double k_h, double k_p,
              double k_h_model, const stumble::StumbleRunSettings& run) {
  return SimulateTripRtd(model, in, k_h, k_p, k_h_model, run).recovered;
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

stumble::StumbleSpec TripRtdStumble(const StepLengthInputs& in, double k_h, double k_h_model,
                                    double k_p) {
  return tracking::TrackedKneeStumble(*in.fit, *in.gait, k_h, k_h_model, k_p, in.knee);
}

TrialRun TrialInProcess(const biped::BipedModel& model, const StepLengthInputs& in, double k_h,
                        double k_p, double k_h_model, const stumble::StumbleRunSettings& run,
                        const TrialConditions& conditions) {
  stumble::StumbleRunSettings from = run;
  if (conditions.start) from.start = conditions.start;
  const stumble::StumbleOutcome o = SimulateTripRtd(model, in, k_h, k_p, k_h_model, from);
  TrialRun out;
  out.cause = o.recovered ? TrialCause::kRecovered : TrialCause::kFellPlanned;
  if (!o.recovered) out.failure = o.failure;
  out.landing = LandingPoint(model, o);
  return out;
}

Stats StatsOf(std::vector<double> v) {
  Stats s;
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.count = static_cast<int>(v.size());
  s.mean = std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
  s.median = v[v.size() / 2];
  s.p99 = v[static_cast<size_t>(0.99 * static_cast<double>(v.size() - 1))];
  s.max = v.back();
  return s;
}

namespace {

// Total length of a set of intervals.
double Measure(const planner::FeasibleSet& intervals) {
  double m = 0.0;
  for (const auto& [lo, hi] : intervals) m += hi - lo;
  return m;
}

// Which constraints over the whole step removed k_p the heel strike alone allowed, and
// whether the heel strike alone is feasible.
void CountActiveSafety(const reach::HeelStrikeSet& set, const targetset::ConvexPolygon& target,
                       const planner::SafetyRows& rows, KhResult* r) {
  const planner::ConstraintPolytope xc = planner::PontryaginDifference(target, set.buffer);
  if (xc.empty()) return;
  const double alone = Measure(planner::FeasibleIntervals(planner::Constraint(set, xc)));
  r->feasible_heel_strike_only |= alone > 0.0;
  planner::SafetyRows knee = rows, clearance = rows;
  knee.clearance.clear();
  clearance.knee = false;
  r->knee_active +=
      Measure(planner::FeasibleIntervals(planner::Constraint(set, xc, &knee))) < alone;
  r->clearance_active +=
      Measure(planner::FeasibleIntervals(planner::Constraint(set, xc, &clearance))) < alone;
}

// The trials' tracker envelope on the plan's knee, as the deployment's tracker admits a command
// (from the fit's onset) and as it follows it (anchored at the onset q0): refusals, 0 or more.
int EnvelopeRefusals(const StepLengthInputs& in, const biped::Vec5& q0, double k_h_model,
                     double k_p) {
  const tracking::KneeTrajectory command(*in.fit, k_h_model, k_p);
  return !tracking::AdmitTrajectory(in.knee.envelope, command).has_value() +
         !tracking::AdmitTrajectory(in.knee.envelope, command.AnchoredAt(q0)).has_value();
}

}  // namespace

void ExperimentSettings::Validate() const {
  TRIPRTD_THROW_UNLESS(subintervals >= 1, "ExperimentSettings.subintervals must be >= 1");
  TRIPRTD_THROW_UNLESS(sampled_k_h >= 1, "ExperimentSettings.sampled_k_h must be >= 1");
  TRIPRTD_THROW_UNLESS(audit_k_h >= 2, "ExperimentSettings.audit_k_h must be >= 2 (both ends)");
  TRIPRTD_THROW_UNLESS(oracle_grid == 0 || oracle_grid >= 2,
                       "ExperimentSettings.oracle_grid must be 0 or >= 2");
  TRIPRTD_THROW_UNLESS(!safety.obstacle_clearance || !obstacles.empty(),
                       "ExperimentSettings.safety.obstacle_clearance needs obstacles (the "
                       "trip's obstacle)");
  step_safety.Validate();
}

planner::StepSafety MakeStepSafety(const biped::BipedModel& model,
                                   const std::vector<StepLengthInputs>& steps,
                                   const ExperimentSettings& settings) {
  std::vector<stumble::StepLengthFit> fits;
  fits.reserve(steps.size());
  for (const StepLengthInputs& s : steps) fits.push_back(*s.fit);
  return planner::StepSafety(model, fits,
                             steps.empty() ? tracking::KneeEnvelope{} : steps.front().knee.envelope,
                             settings.obstacles, settings.step_safety);
}

void PlanInProcess(const reach::HeelStrikeReach& reach, const planner::StepSafety* safety,
                   const StepLengthInputs& in, const biped::Vec5& q0,
                   const ExperimentSettings& settings, KhResult* r_out) {
  TRIPRTD_THROW_UNLESS(safety || !settings.safety.any(),
                       "PlanInProcess: the step-safety constraints are asked for but not given");
  KhResult& r = *r_out;
  const planner::ExactSolver exact;
  const planner::IpoptSolver ipopt(settings.ipopt_settings);
  const int n = settings.subintervals;
  const int s = r.step;
  if (Result<void> in_region = reach.CheckOnset(s, q0); !in_region) {
    r.refused = true;
    r.refusal = in_region.error().message;
    r.exact_status.assign(static_cast<std::size_t>(n), planner::PlanStatus::kBadInput);
    r.exact_us.assign(static_cast<std::size_t>(n), 0.0);
    return;
  }
  // The 10 subproblems one after another, as the paper did.
  for (int ip = 0; ip < n; ++ip) {
    const reach::Subinterval kp = reach::UniformSubinterval(ip, n);
    auto t0 = Clock::now();
    const reach::HeelStrikeSet set =
        ValueOrThrow(reach.Compose(s, q0, r.k_h, kp), "PlanInProcess: the reachable set");
    std::optional<planner::SafetyRows> rows;
    if (settings.safety.any()) {
      rows = ValueOrThrow(safety->Rows(s, q0, r.k_h, kp, settings.safety),
                          "PlanInProcess: the step-safety constraints");
    }
    const planner::PlanResult e = planner::PlanSubproblem(
        set, in.target->target, planner::Cost::Zero(), exact, rows ? &*rows : nullptr);
    r.exact_us.push_back(MicrosSince(t0));
    r.exact_status.push_back(e.status);
    if (rows) CountActiveSafety(set, in.target->target, *rows, &r);
    if (e.feasible() && !r.feasible) {
      r.feasible = true;
      r.k_p_index = ip;
      r.k_p = e.k_p;
      r.margin = e.margin;
    }
    if (settings.ipopt) {
      t0 = Clock::now();
      const reach::HeelStrikeSet set2 =
          ValueOrThrow(reach.Compose(s, q0, r.k_h, kp), "PlanInProcess: the reachable set");
      const planner::PlanResult i = planner::PlanSubproblem(
          set2, in.target->target, planner::Cost::Zero(), ipopt, rows ? &*rows : nullptr);
      r.ipopt_us.push_back(MicrosSince(t0));
      r.ipopt_status.push_back(i.status);
      r.ipopt_deadlines += i.status == planner::PlanStatus::kDeadline;
      if (i.feasible()) {
        const planner::Constraint c(set,
                                    planner::PontryaginDifference(in.target->target, set.buffer),
                                    rows ? &*rows : nullptr);
        bool inside = false;
        for (const auto& [lo, hi] : planner::FeasibleIntervals(c))
          inside |= i.k_p >= lo && i.k_p <= hi;
        r.ipopt_outside_exact += !inside;
      } else if (e.feasible() && i.status != planner::PlanStatus::kDeadline) {
        ++r.ipopt_missed;
      }
    }
  }
  if (r.feasible) r.envelope_refusals = EnvelopeRefusals(in, q0, r.k_h.mid(), r.k_p);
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
    TRIPRTD_THROW_UNLESS(s.gait && s.fit && s.target,
                         "RunExperiment: a step length lacks its inputs");
    fits.push_back(*s.fit);
  }
  const reach::HeelStrikeReach reach(model, fits, settings.subintervals);
  const planner::StepSafety safety = MakeStepSafety(model, steps, settings);
  Rng rng = MakeRng(settings.seed, 0);
  const int n = settings.subintervals;
  ExperimentResult out;
  out.where = backends.where;
  // In process the planned knee is applied exactly: a fall is the plan's.
  // xr_at_plan: X_R(k_p*; K̄h), where the plan says the heel strike will be.
  const auto run_trial = [&](const StepLengthInputs& in, int step, double k_p, double k_h_model,
                             const std::vector<targetset::Point2>& xr_at_plan, Trial* t) {
    const TrialRun run = backends.trial
                             ? backends.trial(in, step, t->k_h, k_p, k_h_model, {})
                             : TrialInProcess(model, in, t->k_h, k_p, k_h_model, settings.trial);
    t->cause = run.cause;
    t->trip_rtd_recovered = run.recovered();
    t->failure = run.recovered() ? std::string() : run.failure;
    if (run.landing) {
      const targetset::Point2 planned =
          PlannedLanding(model, *in.fit, in.fit->onset_state.q, t->k_h, k_p);
      t->landing = LocateLanding(*run.landing, planned, in.target->target, xr_at_plan);
    }
  };
  int done = 0;
  for (int s = 0; s < static_cast<int>(steps.size()); ++s) {
    const StepLengthInputs& in = steps[s];
    if (!settings.only_steps.empty() &&
        std::find(settings.only_steps.begin(), settings.only_steps.end(), s) ==
            settings.only_steps.end()) {
      continue;
    }
    for (int ih = 0; ih < n; ++ih) {
      if (!settings.only_k_h.empty() &&
          std::find(settings.only_k_h.begin(), settings.only_k_h.end(), ih) ==
              settings.only_k_h.end()) {
        continue;
      }
      KhResult r;
      r.step = s;
      r.k_h_index = ih;
      r.step_length = in.fit->step_length;
      r.k_h = reach::UniformSubinterval(ih, n);
      const biped::Vec5& q0 = in.fit->onset_state.q;
      if (backends.plan) {
        backends.plan(in, in.fit->onset_state, &r);
      } else {
        PlanInProcess(reach, &safety, in, q0, settings, &r);
      }

      // Sampled k_h (the paper's 3) with TRIP-RTD and the nominal knee, and the audit.
      std::vector<double> sampled;
      sampled.reserve(static_cast<size_t>(settings.sampled_k_h));
      for (int m = 0; m < settings.sampled_k_h; ++m)
        sampled.push_back(UniformScalar(&rng, r.k_h.lo, r.k_h.hi));
      if (r.feasible) {
        TRIPRTD_THROW_UNLESS(r.k_p_index >= 0 && r.k_p_index < n,
                             "RunExperiment: a feasible K_h without its K_p subproblem");
        const std::vector<targetset::Point2> xr_at_plan = ReachAtPlan(
            ValueOrThrow(reach.Compose(s, q0, r.k_h, reach::UniformSubinterval(r.k_p_index, n)),
                         "RunExperiment: the plan's reachable set"),
            r.k_p);
        for (double k_h : sampled) {
          Trial t;
          t.k_h = k_h;
          run_trial(in, s, r.k_p, r.k_h.mid(), xr_at_plan, &t);
          t.nominal_recovered =
              stumble::SimulateStumble(model, *in.gait, in.toe_catch,
                                       stumble::StumbleSpec::Nominal(k_h), settings.trial)
                  .recovered;
          r.trials.push_back(t);
        }
        for (int m = 0; m < settings.audit_k_h; ++m) {
          Trial t;
          t.audit = true;
          t.k_h = r.k_h.lo + (r.k_h.hi - r.k_h.lo) * m / (settings.audit_k_h - 1);
          run_trial(in, s, r.k_p, r.k_h.mid(), xr_at_plan, &t);
          r.trials.push_back(t);
        }
        for (const Trial& t : r.trials) r.unsound |= t.cause == TrialCause::kFellPlanned;
      }
      // Oracle: does some k_p on a grid recover every sampled k_h?
      for (int g = 0; g < settings.oracle_grid && !r.oracle_feasible; ++g) {
        const double k_p = static_cast<double>(g) / (settings.oracle_grid - 1);
        r.oracle_feasible = std::all_of(sampled.begin(), sampled.end(), [&](double k_h) {
          return Recovers(model, in, k_h, k_p, r.k_h.mid(), settings.trial);
        });
      }
      out.k_h.push_back(std::move(r));
      if (progress) {
        const int total = settings.only_steps.empty()
                              ? static_cast<int>(steps.size())
                              : static_cast<int>(settings.only_steps.size());
        const int per_step =
            settings.only_k_h.empty() ? n : static_cast<int>(settings.only_k_h.size());
        progress(++done, total * per_step);
      }
    }
  }
  out.wall_time = std::chrono::duration<double>(Clock::now() - start).count();
  return out;
}

int ExperimentSummary::Count(TrialCause cause) const {
  const auto it = causes.find(cause);
  return it == causes.end() ? 0 : it->second;
}

double ExperimentSummary::CertifiedOverOracle() const {
  return oracle > 0 ? static_cast<double>(certified_and_oracle) / oracle : 0.0;
}

ExperimentSummary Summarise(const ExperimentResult& result) {
  ExperimentSummary t;
  std::vector<double> es, is, ek, ik, error_x, error_y;
  for (const KhResult& r : result.k_h) {
    ++t.k_h;
    t.feasible += r.feasible;
    t.oracle += r.oracle_feasible;
    t.certified_and_oracle += r.feasible && r.oracle_feasible;
    t.unsound += r.unsound;
    t.ipopt_outside += r.ipopt_outside_exact;
    t.ipopt_missed += r.ipopt_missed;
    t.deadlines += r.ipopt_deadlines;
    t.feasible_heel_strike_only += r.feasible_heel_strike_only;
    t.knee_active += r.knee_active;
    t.clearance_active += r.clearance_active;
    t.subproblems += static_cast<int>(r.exact_status.size());
    t.envelope_refusals += r.envelope_refusals;
    for (const Trial& tr : r.trials) {
      ++t.causes[tr.cause];
      if (tr.landing) {
        LandingSummary& l = t.landing;
        ++l.trials;
        l.in_reach += tr.landing->in_reach();
        l.in_target += tr.landing->in_target();
        l.max_outside_reach = std::max(l.max_outside_reach, tr.landing->reach_distance);
        l.max_outside_target = std::max(l.max_outside_target, tr.landing->target_distance);
        if (tr.cause == TrialCause::kFellPlanned) {
          (tr.landing->in_target() ? l.fell_in_target : l.fell_outside_target) += 1;
        }
        error_x.push_back(std::abs(tr.landing->point.x() - tr.landing->planned.x()));
        error_y.push_back(std::abs(tr.landing->point.y() - tr.landing->planned.y()));
      }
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
  t.landing.error_x = StatsOf(error_x);
  t.landing.error_y = StatsOf(error_y);
  return t;
}

}  // namespace triprtd::experiment
