#include "triprtd/experiment/robustness.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "triprtd/common/check.h"
#include "triprtd/common/rng.h"

namespace triprtd::experiment {
namespace {

using Clock = std::chrono::steady_clock;

// The study's planning and trials through the experiment's backends (or in this process).
class Runner {
 public:
  Runner(const biped::BipedModel& model, const std::vector<StepLengthInputs>& steps,
         const ExperimentSettings& settings, const ExperimentBackends& backends)
      : model_(model),
        settings_(settings),
        backends_(backends),
        reach_(model, FitsOf(steps), settings.subintervals),
        safety_(MakeStepSafety(model, steps, settings)) {
    settings_.ipopt = false;  // the study plans on the exact path only
  }

  KhResult Plan(const StepLengthInputs& in, int step, int ih, const biped::BipedState& onset) {
    KhResult r;
    r.step = step;
    r.k_h_index = ih;
    r.step_length = in.fit->step_length;
    r.k_h = reach::UniformSubinterval(ih, settings_.subintervals);
    if (backends_.plan) {
      backends_.plan(in, onset, &r);
    } else {
      PlanInProcess(reach_, &safety_, in, onset.q, settings_, &r);
    }
    return r;
  }

  // The TRIP-RTD trial of the plan `r` (feasible), located against X_T and X_R(k_p*) at q0.
  void Trial(const StepLengthInputs& in, const KhResult& r, const biped::Vec5& q0,
             const TrialConditions& conditions, RobustTrial* t) const {
    const double k_h_model = r.k_h.mid();
    const TrialRun run =
        backends_.trial
            ? backends_.trial(in, r.step, t->k_h, r.k_p, k_h_model, conditions)
            : TrialInProcess(model_, in, t->k_h, r.k_p, k_h_model, settings_.trial, conditions);
    t->planned = true;
    t->cause = run.cause;
    t->failure = run.recovered() ? std::string() : run.failure;
    if (run.landing) {
      const reach::Subinterval kp = reach::UniformSubinterval(r.k_p_index, settings_.subintervals);
      const std::vector<targetset::Point2> xr = ReachAtPlan(
          ValueOrThrow(reach_.Compose(r.step, q0, r.k_h, kp), "RunRobustness: the plan's set"),
          r.k_p);
      t->landing = LocateLanding(*run.landing, PlannedLanding(model_, *in.fit, q0, t->k_h, r.k_p),
                                 in.target->target, xr);
    }
  }

  stumble::StumbleOutcome Nominal(const StepLengthInputs& in, double k_h,
                                  const TrialConditions& conditions) const {
    stumble::StumbleRunSettings run = settings_.trial;
    if (conditions.start) run.start = conditions.start;
    return stumble::SimulateStumble(model_, *in.gait, in.toe_catch,
                                    stumble::StumbleSpec::Nominal(k_h), run);
  }

  const ExperimentSettings& settings() const { return settings_; }

 private:
  static std::vector<stumble::StepLengthFit> FitsOf(const std::vector<StepLengthInputs>& steps) {
    std::vector<stumble::StepLengthFit> fits;
    for (const StepLengthInputs& s : steps) {
      TRIPRTD_THROW_UNLESS(s.gait && s.fit && s.target,
                           "RunRobustness: a step length lacks its inputs");
      fits.push_back(*s.fit);
    }
    return fits;
  }

  const biped::BipedModel& model_;
  ExperimentSettings settings_;
  const ExperimentBackends& backends_;
  reach::HeelStrikeReach reach_;
  planner::StepSafety safety_;
};

bool Selected(const std::vector<int>& only, int i) {
  return only.empty() || std::find(only.begin(), only.end(), i) != only.end();
}

void RunPerturbed(Runner& runner, const biped::BipedModel& model,
                  const std::vector<StepLengthInputs>& steps, const RobustnessSettings& rs,
                  const std::function<void()>& tick, PerturbedOnsets* out) {
  const ExperimentSettings& settings = runner.settings();
  for (int s = 0; s < static_cast<int>(steps.size()); ++s) {
    if (!Selected(settings.only_steps, s)) continue;
    const StepLengthInputs& in = steps[s];
    // A start whose walk falls is no onset: drawn again, up to 3 attempts per onset.
    for (int o = 0, attempt = 0; o < rs.onsets_per_step && attempt < 3 * rs.onsets_per_step;
         ++attempt) {
      Rng rng = MakeRng(rs.seed,
                        1000 * static_cast<std::uint64_t>(s) + static_cast<std::uint64_t>(attempt));
      ++out->starts;
      Result<biped::BipedState> start = PerturbedStart(model, *in.gait, in.toe_catch.nominal,
                                                       rs.perturbation, settings.trial, &rng);
      if (!start) {
        ++out->walks_fell;
        continue;
      }
      ++o;
      TrialConditions conditions;
      conditions.start = *start;
      StepLengthInputs caught = in;  // the trials' inputs: the catch at the shifted phase
      caught.toe_catch = ShiftedCatch(
          in.toe_catch, UniformScalar(&rng, -rs.perturbation.phase, rs.perturbation.phase));
      for (int ih = 0; ih < settings.subintervals; ++ih) {
        if (!Selected(settings.only_k_h, ih)) continue;
        const reach::Subinterval kh = reach::UniformSubinterval(ih, settings.subintervals);
        RobustTrial t;
        t.step = s;
        t.k_h_index = ih;
        t.k_h = UniformScalar(&rng, kh.lo, kh.hi);
        t.onset_phase = caught.toe_catch.onset_phase;
        const stumble::StumbleOutcome nominal = runner.Nominal(caught, t.k_h, conditions);
        t.nominal_recovered = nominal.recovered;
        t.cause = nominal.recovered ? TrialCause::kRecovered : TrialCause::kFellNominal;
        t.failure = nominal.failure;
        if (nominal.times.onset <= 0.0) {  // fell before the catch: nothing to plan from
          ++out->no_catch;
          out->trials.push_back(t);
          continue;
        }
        const biped::BipedState& onset = nominal.onset_state;
        const biped::BipedState& fitted = in.fit->onset_state;
        t.onset_offset = (onset.q - fitted.q).cwiseAbs().maxCoeff();
        t.onset_velocity_offset = (onset.qd - fitted.qd).cwiseAbs().maxCoeff();
        out->max_onset_offset = std::max(out->max_onset_offset, t.onset_offset);
        out->max_onset_velocity_offset =
            std::max(out->max_onset_velocity_offset, t.onset_velocity_offset);
        const KhResult r = runner.Plan(caught, s, ih, onset);
        t.refused = r.refused;
        if (r.feasible) runner.Trial(caught, r, onset.q, conditions, &t);
        out->trials.push_back(t);
      }
      tick();
    }
  }
}

void RunHeldOut(Runner& runner, const std::vector<StepLengthInputs>& steps,
                const RobustnessSettings& rs, const ExperimentResult& experiment,
                const std::function<void()>& tick, std::vector<HeldOutRun>* out) {
  for (const stumble::HumanVariant& v : rs.held_out) out->push_back({v, {}});
  for (const KhResult& planned : experiment.k_h) {
    if (!planned.feasible) continue;
    const StepLengthInputs& in = steps.at(static_cast<std::size_t>(planned.step));
    const KhResult r = runner.Plan(in, planned.step, planned.k_h_index, in.fit->onset_state);
    for (std::size_t v = 0; v < rs.held_out.size(); ++v) {
      Rng rng =
          MakeRng(rs.seed, 1'000'000 + 1000 * static_cast<std::uint64_t>(v) +
                               static_cast<std::uint64_t>(10 * planned.step + planned.k_h_index));
      for (int m = 0; m < rs.held_out_k_h; ++m) {
        StepLengthInputs human = in;
        human.toe_catch = stumble::WithHuman(in.toe_catch, rs.held_out[v], &rng);
        RobustTrial t;
        t.step = planned.step;
        t.k_h_index = planned.k_h_index;
        t.k_h = r.k_h.lo + (r.k_h.hi - r.k_h.lo) * m / (rs.held_out_k_h - 1);
        t.nominal_recovered = runner.Nominal(human, t.k_h, {}).recovered;
        if (r.feasible) {
          runner.Trial(human, r, in.fit->onset_state.q, {}, &t);
        } else {
          t.cause = t.nominal_recovered ? TrialCause::kRecovered : TrialCause::kFellNominal;
        }
        (*out)[v].trials.push_back(t);
      }
    }
    tick();
  }
}

// A trial's badness for the search: its signed distance to X_T, a fall before the heel strike
// the worst of all, a fall after landing just beyond any landing.
double Badness(const RobustTrial& t) {
  if (!t.landing) return std::numeric_limits<double>::infinity();
  const double fell = t.trip_rtd_recovered() ? 0.0 : 1e3;
  return t.landing->target_distance + fell;
}

void RunAdversarial(Runner& runner, const std::vector<StepLengthInputs>& steps,
                    const RobustnessSettings& rs, const ExperimentResult& experiment,
                    const std::function<void()>& tick, std::vector<AdversarialCase>* out) {
  if (rs.adversarial_grid == 0) return;
  for (const KhResult& planned : experiment.k_h) {
    if (!planned.feasible) continue;
    const auto t0 = Clock::now();
    const StepLengthInputs& in = steps.at(static_cast<std::size_t>(planned.step));
    const KhResult r = runner.Plan(in, planned.step, planned.k_h_index, in.fit->onset_state);
    AdversarialCase c;
    c.step = planned.step;
    c.k_h_index = planned.k_h_index;
    c.k_p = r.k_p;
    if (!r.feasible) {  // the deployment did not re-plan it: nothing to search
      tick();
      continue;
    }
    std::vector<RobustTrial> done;
    const auto simulate = [&](double k_h) {
      RobustTrial t;
      t.step = r.step;
      t.k_h_index = r.k_h_index;
      t.k_h = std::clamp(k_h, r.k_h.lo, r.k_h.hi);
      runner.Trial(in, r, in.fit->onset_state.q, {}, &t);
      done.push_back(t);
      c.unsound += t.unsound();
    };
    const int n = rs.adversarial_grid;
    const double step = (r.k_h.hi - r.k_h.lo) / (n - 1);
    for (int i = 0; i < n; ++i) simulate(r.k_h.lo + step * i);
    const auto worst_of = [&] {
      return std::max_element(done.begin(), done.end(),
                              [](const auto& a, const auto& b) { return Badness(a) < Badness(b); });
    };
    const double centre = worst_of()->k_h;
    // Between the worst and its grid neighbours, alternately above and below: ±step·j/(h+1),
    // j = 1..h, h = ⌈refine/2⌉; points beyond K̄h's ends are left out (the ends are on the grid).
    const int half = (rs.adversarial_refine + 1) / 2;
    for (int i = 0; i < rs.adversarial_refine; ++i) {
      const int j = i / 2 + 1;  // 1, 1, 2, 2, …
      const double offset = (i % 2 == 0 ? 1.0 : -1.0) * step * j / (half + 1);
      const double k_h = centre + offset;
      if (k_h >= r.k_h.lo - 1e-12 && k_h <= r.k_h.hi + 1e-12) simulate(k_h);
    }
    const RobustTrial& worst = *worst_of();
    c.worst_k_h = worst.k_h;
    c.worst_distance =
        worst.landing ? worst.landing->target_distance : std::numeric_limits<double>::infinity();
    c.worst_cause = worst.cause;
    c.simulations = static_cast<int>(done.size());
    // Then q0: the worst k_h with the catch's phase on a grid over ±phase, each onset measured
    // (nominal knee), planned and, with a plan, simulated.
    const int m = rs.adversarial_onsets;
    const double phase = rs.perturbation.phase;
    for (int j = 0; j < m && phase > 0; ++j) {
      const double shift = m == 1 ? 0.0 : -phase + 2.0 * phase * j / (m - 1);
      StepLengthInputs caught = in;
      caught.toe_catch = ShiftedCatch(in.toe_catch, shift);
      const stumble::StumbleOutcome nominal = runner.Nominal(caught, c.worst_k_h, {});
      ++c.simulations;
      if (nominal.times.onset <= 0.0) continue;
      const KhResult q = runner.Plan(caught, r.step, r.k_h_index, nominal.onset_state);
      c.onsets_refused += q.refused;
      if (!q.feasible) continue;
      RobustTrial t;
      t.step = r.step;
      t.k_h_index = r.k_h_index;
      t.k_h = c.worst_k_h;
      t.onset_phase = caught.toe_catch.onset_phase;
      runner.Trial(caught, q, nominal.onset_state.q, {}, &t);
      ++c.simulations;
      ++c.onsets_planned;
      c.onsets_unsound += t.unsound();
      if (c.onsets_planned == 1 || Badness(t) > c.worst_onset_badness) {
        c.worst_onset_badness = Badness(t);
        c.worst_onset_phase = t.onset_phase;
        c.worst_onset_distance =
            t.landing ? t.landing->target_distance : std::numeric_limits<double>::infinity();
        c.worst_onset_cause = t.cause;
      }
    }
    c.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    out->push_back(c);
    tick();
  }
}

}  // namespace

void RobustnessSettings::Validate() const {
  TRIPRTD_THROW_UNLESS(onsets_per_step >= 0, "RobustnessSettings.onsets_per_step must be >= 0");
  TRIPRTD_THROW_UNLESS(held_out_k_h >= 2, "RobustnessSettings.held_out_k_h must be >= 2");
  TRIPRTD_THROW_UNLESS(adversarial_grid == 0 || adversarial_grid >= 2,
                       "RobustnessSettings.adversarial_grid must be 0 or >= 2");
  TRIPRTD_THROW_UNLESS(adversarial_refine >= 0,
                       "RobustnessSettings.adversarial_refine must be >= 0");
  TRIPRTD_THROW_UNLESS(adversarial_onsets >= 0,
                       "RobustnessSettings.adversarial_onsets must be >= 0");
  perturbation.Validate();
}

RobustnessResult RunRobustness(const biped::BipedModel& model,
                               const std::vector<StepLengthInputs>& steps,
                               const ExperimentSettings& settings,
                               const RobustnessSettings& robustness,
                               const ExperimentResult& experiment,
                               const std::function<void(int, int)>& progress,
                               const ExperimentBackends& backends) {
  settings.Validate();
  robustness.Validate();
  const auto start = Clock::now();
  Runner runner(model, steps, settings, backends);
  int selected_steps = 0;
  for (int s = 0; s < static_cast<int>(steps.size()); ++s)
    selected_steps += Selected(settings.only_steps, s);
  int feasible = 0;
  for (const KhResult& r : experiment.k_h) feasible += r.feasible;
  const int total = selected_steps * robustness.onsets_per_step +
                    feasible * (robustness.adversarial_grid > 0 ? 2 : 1);
  int done = 0;
  const std::function<void()> tick = [&] {
    if (progress) progress(++done, total);
  };
  RobustnessResult out;
  out.where = backends.where;
  RunPerturbed(runner, model, steps, robustness, tick, &out.perturbed);
  RunHeldOut(runner, steps, robustness, experiment, tick, &out.held_out);
  RunAdversarial(runner, steps, robustness, experiment, tick, &out.adversarial);
  out.wall_time = std::chrono::duration<double>(Clock::now() - start).count();
  return out;
}

RobustCounts CountTrials(const std::vector<RobustTrial>& trials) {
  RobustCounts c;
  for (const RobustTrial& t : trials) {
    ++c.trials;
    c.trip_rtd += t.trip_rtd_recovered();
    c.nominal += t.nominal_recovered;
    c.planned += t.planned;
    c.refused += t.refused;
    c.unsound += t.unsound();
    if (t.landing) {
      ++c.landings;
      c.in_reach += t.landing->in_reach();
      c.in_target += t.landing->in_target();
      c.max_outside_reach = std::max(c.max_outside_reach, t.landing->reach_distance);
      c.max_outside_target = std::max(c.max_outside_target, t.landing->target_distance);
      if (t.unsound()) (t.landing->in_target() ? c.unsound_in_target : c.unsound_outside_target)++;
    }
  }
  return c;
}

}  // namespace triprtd::experiment
