#include "triprtd/gait/gait_library.h"

#include <algorithm>
#include <cmath>

#include "triprtd/biped/phase.h"
#include "triprtd/gait/bezier.h"

namespace triprtd::gait {
namespace {

GaitEntry SolveAndCheck(const biped::BipedModel& model, GaitDesign design, double step_length,
                        const GaitGuess& guess, const AnalysisSettings& analysis) {
  GaitEntry entry;
  entry.step_length = step_length;
  design.step_length = step_length;
  Result<GaitSolution> solution = OptimizeGait(model, design, guess);
  if (!solution) {
    entry.error = solution.error().message;
    return entry;
  }
  entry.report = solution->report;
  entry.gait = solution->gait;
  Result<GaitAnalysis> checked = AnalyzeGait(model, entry.gait, analysis);
  if (!checked) {
    entry.error = checked.error().message;
    return entry;
  }
  entry.analysis = *checked;
  if (entry.analysis.gait_step_residual > analysis.fixed_point_tolerance) {
    entry.error = "gait " + std::to_string(step_length) +
                  " m: one step from the gait misses it by " +
                  std::to_string(entry.analysis.gait_step_residual) + " (scaled)";
  } else if (!(entry.analysis.spectral_radius < 1.0)) {
    entry.error = "gait " + std::to_string(step_length) + " m: unstable, spectral radius " +
                  std::to_string(entry.analysis.spectral_radius);
  } else if (!entry.analysis.perturbations_converged) {
    entry.error =
        "gait " + std::to_string(step_length) + " m: ±5 % velocity perturbation did not converge";
  } else if (!entry.analysis.phase_monotonic) {
    entry.error = "gait " + std::to_string(step_length) + " m: θ not strictly increasing";
  } else if (entry.analysis.max_abs_torque > design.torque_limit + 1e-9) {
    entry.error = "gait " + std::to_string(step_length) + " m: torque above the bound";
  } else {
    entry.ok = true;
  }
  return entry;
}

}  // namespace

Result<GaitGuess> GuessFromSimulatedStep(const biped::SimulationResult& result, int step_index) {
  if (step_index < 0 || step_index >= static_cast<int>(result.steps.size())) {
    return Fail("GuessFromSimulatedStep: no step " + std::to_string(step_index));
  }
  const biped::StepRecord& step = result.steps[step_index];
  const double theta_plus = biped::Phase(step.start_state.q);
  const double theta_minus = biped::Phase(step.pre_impact.q);
  if (!(theta_minus > theta_plus)) return Fail("GuessFromSimulatedStep: θ does not increase");
  std::vector<double> s;
  std::vector<biped::Vec4> y;
  for (const biped::Sample& sample : result.samples) {
    if (sample.step_index != step_index || sample.t <= step.start_time || sample.t >= step.end_time)
      continue;
    s.push_back((biped::Phase(sample.x.q) - theta_plus) / (theta_minus - theta_plus));
    y.push_back(sample.x.q.tail<4>());
  }
  if (s.size() < 20) return Fail("GuessFromSimulatedStep: fewer than 20 samples in the step");
  Eigen::VectorXd sv(static_cast<int>(s.size()));
  Eigen::Matrix<double, 4, Eigen::Dynamic> ym(4, static_cast<int>(s.size()));
  for (std::size_t i = 0; i < s.size(); ++i) {
    sv[static_cast<int>(i)] = s[i];
    ym.col(static_cast<int>(i)) = y[i];
  }
  GaitGuess guess;
  guess.alpha = FitBezier<4, kBezierDegree + 1>(sv, ym);
  guess.theta_minus = theta_minus;
  const double rate = biped::PhaseRate(step.pre_impact.qd);
  guess.zeta_minus = 0.5 * rate * rate;
  return guess;
}

std::vector<GaitEntry> BuildGaitLibrary(const biped::BipedModel& model, const GaitDesign& design,
                                        const std::vector<double>& step_lengths,
                                        const GaitGuess& seed, double seed_step_length,
                                        const AnalysisSettings& analysis,
                                        const GaitProgress& progress) {
  const int n = static_cast<int>(step_lengths.size());
  std::vector<GaitEntry> entries(n);
  if (n == 0) return entries;
  // Order: nearest to the seed first, then outward in both directions, each warm-started
  // from the last success on its side.
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return step_lengths[a] < step_lengths[b]; });
  int start = 0;
  for (int k = 1; k < n; ++k) {
    if (std::abs(step_lengths[order[k]] - seed_step_length) <
        std::abs(step_lengths[order[start]] - seed_step_length)) {
      start = k;
    }
  }
  int done = 0;
  auto run = [&](int k, const GaitGuess& guess) -> const GaitEntry& {
    const int i = order[k];
    entries[i] = SolveAndCheck(model, design, step_lengths[i], guess, analysis);
    if (progress) progress(done, n, entries[i]);
    ++done;
    return entries[i];
  };
  const GaitEntry& first = run(start, seed);
  for (int direction : {+1, -1}) {
    GaitGuess guess = first.report.converged ? GuessFromGait(first.gait) : seed;
    for (int k = start + direction; k >= 0 && k < n; k += direction) {
      const GaitEntry& e = run(k, guess);
      if (e.report.converged) guess = GuessFromGait(e.gait);
    }
  }
  return entries;
}

}  // namespace triprtd::gait
