#include "triprtd/tracking/knee_tracker.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <sstream>

#include "triprtd/biped/phase.h"
#include "triprtd/common/check.h"

namespace triprtd::tracking {

void KneeEnvelope::Validate() const {
  TRIPRTD_THROW_UNLESS(std::isfinite(q_min), "KneeEnvelope.q_min must be finite, got " << q_min);
  TRIPRTD_THROW_UNLESS(std::isfinite(q_max), "KneeEnvelope.q_max must be finite, got " << q_max);
  TRIPRTD_THROW_UNLESS(q_min < q_max,
                       "KneeEnvelope: need q_min < q_max, got [" << q_min << ", " << q_max << "]");
  TRIPRTD_THROW_UNLESS(std::isfinite(rate_max) && rate_max > 0,
                       "KneeEnvelope.rate_max must be finite and > 0, got " << rate_max);
  TRIPRTD_THROW_UNLESS(std::isfinite(torque_max) && torque_max > 0,
                       "KneeEnvelope.torque_max must be > 0");
}

KneeTracker::KneeTracker(const gait::Gait& gait, KneeGains gains, KneeEnvelope envelope)
    : gait_(gait), gains_(gains), envelope_(envelope) {
  envelope_.Validate();
  TRIPRTD_THROW_UNLESS(
      std::isfinite(gains_.kp) && gains_.kp >= 0 && std::isfinite(gains_.kd) && gains_.kd >= 0,
      "KneeGains must be finite and >= 0");
}

Result<void> AdmitTrajectory(const KneeEnvelope& envelope, const KneeTrajectory& trajectory) {
  constexpr int kPoints = 101;
  for (int i = 0; i < kPoints; ++i) {
    const double tau = static_cast<double>(i) / (kPoints - 1);
    const KneeReference r = trajectory.AtTau(tau);
    std::ostringstream why;
    if (!std::isfinite(r.q) || !std::isfinite(r.rate)) {
      why << "knee reference not finite at tau " << tau;
    } else if (r.q < envelope.q_min || r.q > envelope.q_max) {
      why << "knee angle " << r.q << " rad at tau " << tau << " outside [" << envelope.q_min << ", "
          << envelope.q_max << "]";
    } else if (std::abs(r.rate) > envelope.rate_max) {
      why << "knee rate " << r.rate << " rad/s at tau " << tau << " beyond " << envelope.rate_max;
    }
    if (!why.str().empty()) return Fail(why.str());
  }
  return {};
}

KneeTorque KneeTracker::Torque(const KneeTrajectory& trajectory, const biped::BipedState& x) const {
  KneeTorque out;
  out.reference = trajectory.At(x);
  const double theta = std::clamp(biped::Phase(x.q), gait_.theta_plus, gait_.theta_minus);
  const double feedforward = gait_.FeedforwardAt(gait_.ReferenceAt(theta).s)[3];
  const double u = feedforward - gains_.kp * (x.q[biped::kStanceKnee] - out.reference.q) -
                   gains_.kd * (x.qd[biped::kStanceKnee] - out.reference.rate);
  out.torque = std::clamp(u, -envelope_.torque_max, envelope_.torque_max);
  out.saturated = out.torque != u;
  return out;
}

KneeTrackingSettings KneeTrackingSettings::FromToeCatch(const stumble::ToeCatchConfig& config,
                                                        double tick) {
  KneeTrackingSettings s;
  s.tick = tick;
  s.gains = {config.knee_kp, config.knee_kd};
  s.envelope.torque_max = config.torque_limit;
  return s;
}

stumble::StumbleSpec TrackedKneeStumble(const stumble::StepLengthFit& fit, const gait::Gait& gait,
                                        double k_h, double k_h_model, double k_p,
                                        const KneeTrackingSettings& settings) {
  TRIPRTD_THROW_UNLESS(std::isfinite(k_h) && k_h >= 0.0 && k_h <= 1.0,
                       "TrackedKneeStumble: k_h must be in [0, 1], got " << k_h);
  TRIPRTD_THROW_UNLESS(std::isfinite(settings.tick) && settings.tick >= 0.0,
                       "KneeTrackingSettings.tick must be >= 0, got " << settings.tick);
  // Anchored at the first state the knee sees: the catch (the stumble spec's first call).
  const auto anchored = std::make_shared<std::optional<KneeTrajectory>>();
  const KneeTrajectory trajectory(fit, k_h_model, k_p);
  const auto at = [anchored, trajectory](const biped::BipedState& x) -> const KneeTrajectory& {
    if (!*anchored) anchored->emplace(trajectory.AnchoredAt(x.q));
    return **anchored;
  };
  if (settings.tick == 0.0) {
    // Continuous: the toe-catch controller applies feedforward + PD with its own gains.
    return stumble::StumbleSpec::Tracking(k_h,
                                          [at](double, const biped::BipedState& x, double* rate) {
                                            const KneeReference r = at(x).At(x);
                                            *rate = r.rate;
                                            return r.q;
                                          });
  }
  const KneeTracker tracker(gait, settings.gains, settings.envelope);
  return stumble::StumbleSpec::Sampled(
      k_h,
      [at, tracker](double, const biped::BipedState& x) { return tracker.Torque(at(x), x).torque; },
      settings.tick);
}

}  // namespace triprtd::tracking
