#include "triprtd/stumble/stumble_fits.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/QR>

#include "triprtd/biped/phase.h"
#include "triprtd/common/check.h"

namespace triprtd::stumble {
namespace {

TimeNormalisation NormalisationOf(const StumbleTimes& times) {
  return {times.onset, times.release, times.strike};
}

// Least squares of y ≈ c0 + c1 k.
AffineInK FitAffine(const std::vector<double>& k, const std::vector<double>& y) {
  const auto n = static_cast<Eigen::Index>(k.size());
  Eigen::MatrixXd a(n, 2);
  Eigen::VectorXd b(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    a(i, 0) = 1.0;
    a(i, 1) = k[static_cast<size_t>(i)];
    b[i] = y[static_cast<size_t>(i)];
  }
  const Eigen::Vector2d c = a.colPivHouseholderQr().solve(b);
  return {c[0], c[1]};
}

double KFor(int joint, double k_h, double k_p) { return joint == biped::kStanceKnee ? k_p : k_h; }

}  // namespace

biped::Vec5 StepLengthFit::Offset(double tau, double k_h, double k_p) const {
  biped::Vec5 out;
  for (int i = 0; i < biped::kNq; ++i) out[i] = joints[i].Position(tau, KFor(i, k_h, k_p));
  return out;
}

biped::Vec5 StepLengthFit::VelocityPerTau(double tau, double k_h, double k_p) const {
  biped::Vec5 out;
  for (int i = 0; i < biped::kNq; ++i) out[i] = joints[i].Velocity(tau, KFor(i, k_h, k_p));
  return out;
}

double StepLengthFit::TauRate(double tau, double k_h) const {
  TRIPRTD_THROW_UNLESS(tau >= 0.0 && tau <= 1.0, "tau must be in [0, 1], got " << tau);
  const double duration = tau <= kStumbleEnd ? catch_duration(k_h) : after_duration(k_h);
  return kStumbleEnd / duration;
}

double StepLengthFit::TimeAt(double tau, double k_h) const {
  TRIPRTD_THROW_UNLESS(tau >= 0.0 && tau <= 1.0, "tau must be in [0, 1], got " << tau);
  if (tau <= kStumbleEnd) return tau / kStumbleEnd * catch_duration(k_h);
  return catch_duration(k_h) + (tau - kStumbleEnd) / kStumbleEnd * after_duration(k_h);
}

biped::BipedState StepLengthFit::StateAt(double tau, double k_h, double k_p) const {
  biped::BipedState x;
  x.prosthesis_in_stance = onset_state.prosthesis_in_stance;
  x.q = onset_state.q + Offset(tau, k_h, k_p);
  x.qd = VelocityPerTau(tau, k_h, k_p) * TauRate(tau, k_h);
  return x;
}

double StepLengthFit::TauAtPhase(double theta, double k_h, double k_p) const {
  auto phase = [&](double tau) { return biped::Phase(onset_state.q + Offset(tau, k_h, k_p)); };
  double lo = 0.0, hi = 1.0;
  if (theta <= phase(lo)) return lo;
  if (theta >= phase(hi)) return hi;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (phase(mid) < theta ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

Result<StepLengthFit> FitStepLength(const biped::BipedModel& model,
                                    const StepLengthRecoveries& recoveries,
                                    const FitSettings& settings) {
  TRIPRTD_THROW_UNLESS(
      std::isfinite(settings.heel_strike_weight) && settings.heel_strike_weight >= 0.0,
      "FitSettings.heel_strike_weight must be >= 0, got " << settings.heel_strike_weight);
  StepLengthFit fit;
  fit.gait_index = recoveries.gait_index;
  fit.step_length = recoveries.step_length;
  const std::string where = "step length " + std::to_string(recoveries.step_length) + " m";
  const int n = static_cast<int>(recoveries.trials.size());
  for (int j = 0; j < n; ++j) {
    (j % kFitEvery == 0 ? fit.fit_trials : fit.held_out_trials).push_back(j);
  }
  if (fit.fit_trials.size() < 2) return Fail(where + ": fewer than two trials to fit");
  for (int j : fit.fit_trials) {
    const RecoveryTrial& trial = recoveries.trials[j];
    if (!trial.outcome.recovered) {
      return Fail(where + ": fitted trial k = " + std::to_string(trial.k) + " did not recover (" +
                  trial.outcome.failure + ")");
    }
  }
  fit.onset_state = recoveries.trials[fit.fit_trials[0]].outcome.onset_state;

  // Velocity samples per joint; durations per trial.
  std::array<std::vector<VelocitySample>, biped::kNq> samples;
  std::array<std::vector<DisplacementSample>, biped::kNq> displacements;
  std::vector<double> ks, catch_durations, after_durations;
  for (int j : fit.fit_trials) {
    const RecoveryTrial& trial = recoveries.trials[j];
    const TimeNormalisation norm = NormalisationOf(trial.outcome.times);
    norm.Validate();
    // The heel-strike state (FitSettings): its velocity (the last sample, τ = 1) and its
    // position (the displacement since onset), weighted against the rest of its piece.
    const std::vector<biped::Sample>& trajectory = trial.outcome.result.samples;
    const double after_samples = static_cast<double>(
        std::count_if(trajectory.begin(), trajectory.end(),
                      [&](const biped::Sample& s) { return norm.Tau(s.t) > kStumbleEnd; }));
    for (const biped::Sample& s : trajectory) {
      const double tau = std::clamp(norm.Tau(s.t), 0.0, 1.0);
      const double rate = norm.TauRate(tau);
      const double weight = tau == 1.0 && settings.heel_strike_weight > 0.0
                                ? std::max(1.0, settings.heel_strike_weight * after_samples)
                                : 1.0;
      for (int i = 0; i < biped::kNq; ++i) {
        samples[i].push_back({tau, trial.k, s.x.qd[i] / rate, weight});
      }
    }
    if (settings.heel_strike_weight > 0.0) {
      for (int i = 0; i < biped::kNq; ++i) {
        displacements[i].push_back({trial.k,
                                    trial.outcome.pre_impact.q[i] - trial.outcome.onset_state.q[i],
                                    std::max(1.0, settings.heel_strike_weight * after_samples)});
      }
    }
    ks.push_back(trial.k);
    catch_durations.push_back(norm.t_catch_end - norm.t_onset);
    after_durations.push_back(norm.t_strike - norm.t_catch_end);
  }
  for (int i = 0; i < biped::kNq; ++i) {
    Result<JointVelocityFit> joint = FitJointVelocity(samples[i], displacements[i]);
    if (!joint)
      return Fail(where + ", joint " + biped::kCoordinateNames[i] + ": " + joint.error().message);
    fit.joints[i] = *joint;
  }
  fit.catch_duration = FitAffine(ks, catch_durations);
  fit.after_duration = FitAffine(ks, after_durations);

  // Quality: velocity RMS on fitted and held-out trials, duration RMS, heel-strike error.
  auto rms_over = [&](const std::vector<int>& trials, std::array<double, biped::kNq>* out) {
    std::array<double, biped::kNq> sum{};
    long count = 0;
    for (int j : trials) {
      const RecoveryTrial& trial = recoveries.trials[j];
      if (!trial.outcome.completed_stumble_step) continue;
      const TimeNormalisation norm = NormalisationOf(trial.outcome.times);
      for (const biped::Sample& s : trial.outcome.result.samples) {
        const double tau = std::clamp(norm.Tau(s.t), 0.0, 1.0);
        const double rate = norm.TauRate(tau);
        for (int i = 0; i < biped::kNq; ++i) {
          const double e = fit.joints[i].Velocity(tau, trial.k) - s.x.qd[i] / rate;
          sum[i] += e * e;
        }
        ++count;
      }
    }
    for (int i = 0; i < biped::kNq; ++i)
      (*out)[i] = count ? std::sqrt(sum[i] / static_cast<double>(count)) : 0.0;
  };
  rms_over(fit.fit_trials, &fit.fit_rms);
  rms_over(fit.held_out_trials, &fit.held_out_rms);
  double duration_sq = 0;
  int duration_count = 0;
  for (const RecoveryTrial& trial : recoveries.trials) {
    if (!trial.outcome.completed_stumble_step) {
      fit.heel_strike_error.push_back(std::nan(""));
      continue;
    }
    const StumbleTimes& t = trial.outcome.times;
    const double e1 = fit.catch_duration(trial.k) - (t.release - t.onset);
    const double e2 = fit.after_duration(trial.k) - (t.strike - t.release);
    duration_sq += e1 * e1 + e2 * e2;
    duration_count += 2;
    const biped::Vec5 q_fit = fit.onset_state.q + fit.Offset(1.0, trial.k, trial.k);
    const biped::Vec2 foot_fit = model.Position(biped::Point::kSwingFoot, q_fit, true);
    const biped::Vec2 foot_sim =
        model.Position(biped::Point::kSwingFoot, trial.outcome.pre_impact.q, true);
    fit.heel_strike_error.push_back((foot_fit - foot_sim).norm());
  }
  fit.duration_rms = duration_count ? std::sqrt(duration_sq / duration_count) : 0.0;
  return fit;
}

}  // namespace triprtd::stumble
