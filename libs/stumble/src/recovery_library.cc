#include "triprtd/stumble/recovery_library.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "triprtd/common/check.h"

namespace triprtd::stumble {
namespace {

// Recovered flags on the (during, after) grid, row-major in `during`.
struct PlanGrid {
  int n = 0;
  double v_min = 0, step = 0;
  std::vector<char> ok;
  std::vector<int> robustness;
  double Speed(int i) const { return v_min + step * i; }
  int Nearest(double v) const {
    return std::clamp(static_cast<int>(std::lround((v - v_min) / step)), 0, n - 1);
  }
  int Robustness(double during, double after) const {
    return robustness[Nearest(during) * n + Nearest(after)];
  }
};

void ComputeRobustness(PlanGrid* grid) {
  const int n = grid->n;
  grid->robustness.assign(static_cast<size_t>(n) * n, 0);
  std::vector<std::pair<int, int>> failures;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (!grid->ok[i * n + j]) failures.emplace_back(i, j);
    }
  }
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (!grid->ok[i * n + j]) continue;
      // Cells outside the grid count as failures: robustness reaches at most the border.
      int d = std::min({i + 1, j + 1, n - i, n - j});
      for (const auto& [fi, fj] : failures) {
        d = std::min(d, std::max(std::abs(fi - i), std::abs(fj - j)));
      }
      grid->robustness[i * n + j] = d;
    }
  }
}

}  // namespace

void KneeSearchSettings::Validate() const {
  TRIPRTD_THROW_UNLESS(
      std::isfinite(velocity_min) && std::isfinite(velocity_max) && velocity_min < velocity_max,
      "KneeSearchSettings: need velocity_min < velocity_max, got " << velocity_min << ", "
                                                                   << velocity_max);
  TRIPRTD_THROW_UNLESS(grid >= 2 && grid <= 401, "KneeSearchSettings.grid must be in [2, 401]");
  TRIPRTD_THROW_UNLESS(configurations >= 2, "KneeSearchSettings.configurations must be >= 2");
}

void TrimToStumbleStep(StumbleOutcome* outcome) {
  std::vector<biped::Sample> kept;
  biped::Sample first;
  first.t = outcome->times.onset;
  first.x = outcome->onset_state;
  kept.push_back(first);
  for (const biped::Sample& s : outcome->result.samples) {
    if (s.step_index == 0 && s.t > outcome->times.onset &&
        (!outcome->completed_stumble_step || s.t < outcome->times.strike)) {
      kept.push_back(s);
    }
  }
  if (outcome->completed_stumble_step) {
    biped::Sample last;
    last.t = outcome->times.strike;
    last.x = outcome->pre_impact;
    kept.push_back(last);
  }
  outcome->result.samples = std::move(kept);
}

StepLengthRecoveries BuildRecoveries(const biped::BipedModel& model, const gait::Gait& gait,
                                     int gait_index, const ToeCatchConfig& config,
                                     const StumbleRunSettings& run,
                                     const KneeSearchSettings& search,
                                     const std::function<void(int, int)>& progress) {
  search.Validate();
  StepLengthRecoveries out;
  out.gait_index = gait_index;
  out.step_length = gait.step_length;
  const int nk = search.configurations;
  auto k_of = [nk](int j) { return static_cast<double>(j) / (nk - 1); };

  StumbleRunSettings grid_run = run;
  grid_run.sample_interval = 0.0;  // the grid only needs the verdicts
  std::vector<PlanGrid> grids(nk);
  for (int j = 0; j < nk; ++j) {
    PlanGrid& g = grids[j];
    g.n = search.grid;
    g.v_min = search.velocity_min;
    g.step = (search.velocity_max - search.velocity_min) / (search.grid - 1);
    g.ok.assign(static_cast<size_t>(g.n) * g.n, 0);
    for (int a = 0; a < g.n; ++a) {
      for (int b = 0; b < g.n; ++b) {
        const StumbleSpec spec =
            StumbleSpec::Planned(k_of(j), KneeVelocityPlan{g.Speed(a), g.Speed(b)});
        g.ok[a * g.n + b] =
            static_cast<char>(SimulateStumble(model, gait, config, spec, grid_run).recovered);
        out.grid_recovering += g.ok[a * g.n + b];
        ++out.grid_plans;
      }
    }
    ComputeRobustness(&g);
    if (progress) progress(j + 1, nk);
  }

  // Endpoint pair with the largest least robustness along the interpolation.
  const PlanGrid& g0 = grids.front();
  const PlanGrid& g1 = grids.back();
  const int n = g0.n;
  int best = 0;
  double best_gap = -1.0, best_norm = std::numeric_limits<double>::infinity();
  for (int a = 0; a < n * n; ++a) {
    if (!g0.robustness[a]) continue;
    const KneeVelocityPlan p0{g0.Speed(a / n), g0.Speed(a % n)};
    for (int b = 0; b < n * n; ++b) {
      if (g1.robustness[b] < std::max(best, 1)) continue;
      const KneeVelocityPlan p1{g1.Speed(b / n), g1.Speed(b % n)};
      int least = std::min(g0.robustness[a], g1.robustness[b]);
      for (int j = 1; j + 1 < nk && least >= std::max(best, 1); ++j) {
        const double k = k_of(j);
        least = std::min(least, grids[j].Robustness((1 - k) * p0.during + k * p1.during,
                                                    (1 - k) * p0.after + k * p1.after));
      }
      if (least < std::max(best, 1)) continue;
      const double gap = std::hypot(p1.during - p0.during, p1.after - p0.after);
      const double norm = std::hypot(p0.during, p0.after) + std::hypot(p1.during, p1.after);
      if (least > best || gap > best_gap + 1e-12 ||
          (std::abs(gap - best_gap) <= 1e-12 && norm < best_norm)) {
        best = least;
        best_gap = gap;
        best_norm = norm;
        out.plan_k0 = p0;
        out.plan_k1 = p1;
      }
    }
  }
  out.least_robustness = best;

  StumbleRunSettings keep = run;
  if (keep.sample_interval <= 0.0) keep.sample_interval = 0.002;
  for (int j = 0; j < nk; ++j) {
    RecoveryTrial trial;
    trial.k = k_of(j);
    const double k = trial.k;
    trial.knee = {(1 - k) * out.plan_k0.during + k * out.plan_k1.during,
                  (1 - k) * out.plan_k0.after + k * out.plan_k1.after};
    trial.outcome = SimulateStumble(model, gait, config, StumbleSpec::Planned(k, trial.knee), keep);
    trial.robustness = grids[j].Robustness(trial.knee.during, trial.knee.after);
    if (!trial.outcome.recovered || best == 0) {
      // Fall back to this k's own most robust grid plan.
      const PlanGrid& g = grids[j];
      const auto it = std::max_element(g.robustness.begin(), g.robustness.end());
      if (*it > 0) {
        const int cell = static_cast<int>(it - g.robustness.begin());
        trial.knee = {g.Speed(cell / g.n), g.Speed(cell % g.n)};
        trial.interpolated = false;
        trial.robustness = *it;
        trial.outcome =
            SimulateStumble(model, gait, config, StumbleSpec::Planned(k, trial.knee), keep);
      }
    }
    trial.nominal = SimulateStumble(model, gait, config, StumbleSpec::Nominal(k), grid_run);
    TrimToStumbleStep(&trial.outcome);
    out.trials.push_back(std::move(trial));
  }
  return out;
}

}  // namespace triprtd::stumble
