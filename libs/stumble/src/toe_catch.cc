#include "triprtd/stumble/toe_catch.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "triprtd/biped/phase.h"
#include "triprtd/common/check.h"
#include "triprtd/stumble/swing_leg_ik.h"

namespace triprtd::stumble {

using biped::BipedState;
using biped::ControlContext;
using biped::Torques;

void ToeCatchConfig::Validate() const {
  TRIPRTD_THROW_UNLESS(onset_phase > 0.0 && onset_phase < release_phase && release_phase < 1.0,
                       "ToeCatchConfig: need 0 < onset_phase < release_phase < 1, got "
                           << onset_phase << ", " << release_phase);
  TRIPRTD_THROW_UNLESS(base_of_support_range >= 0.0 && base_of_support_range < 0.5,
                       "ToeCatchConfig.base_of_support_range must be in [0, 0.5), got "
                           << base_of_support_range);
  TRIPRTD_THROW_UNLESS(recovery_time_fraction > 0.0 && recovery_time_fraction <= 2.0,
                       "ToeCatchConfig.recovery_time_fraction must be in (0, 2], got "
                           << recovery_time_fraction);
  TRIPRTD_THROW_UNLESS(std::isfinite(knee_lift) && knee_lift >= 0.0 && knee_lift < 1.5,
                       "ToeCatchConfig.knee_lift must be in [0, 1.5) rad, got " << knee_lift);
  TRIPRTD_THROW_UNLESS(std::isfinite(retraction_rate) && retraction_rate >= 0.0,
                       "ToeCatchConfig.retraction_rate must be finite and >= 0, got "
                           << retraction_rate);
  for (double gain : {swing_kp, swing_kd, torso_kp, torso_kd, knee_kp, knee_kd}) {
    TRIPRTD_THROW_UNLESS(std::isfinite(gain) && gain >= 0.0,
                         "ToeCatchConfig: PD gains must be finite and >= 0, got " << gain);
  }
  TRIPRTD_THROW_UNLESS(torque_limit > 0.0 && hold_torque_limit > 0.0,
                       "ToeCatchConfig: torque_limit and hold_torque_limit must be > 0");
  nominal.Validate();
}

FinalConfiguration FinalSwingConfiguration(const biped::BipedModel& model,
                                           const gait::Gait& gait, const ToeCatchConfig& config,
                                           double k) {
  TRIPRTD_THROW_UNLESS(std::isfinite(k) && k >= 0.0 && k <= 1.0,
                       "final configuration k must be in [0, 1], got " << k);
  using biped::Point;
  const bool pis = true;
  biped::Vec5 q = gait.ReferenceAt(gait.theta_minus).q;
  const double hip_x = model.Position(Point::kHip, q, pis).x();
  const double nominal_length = model.Position(Point::kSwingFoot, q, pis).x();
  FinalConfiguration out;
  out.step_length = nominal_length * (1.0 + config.base_of_support_range * (2.0 * k - 1.0));
  // Newton on q_h3 alone for the foot's x relative to the hip (the hip does not move with it).
  const double target = (nominal_length - hip_x) + 0.5 * (out.step_length - nominal_length);
  for (int iteration = 0; iteration < 30; ++iteration) {
    const double error = target - (model.Position(Point::kSwingFoot, q, pis).x() - hip_x);
    if (std::abs(error) < 1e-12) break;
    q[biped::kSwingHip] += error / model.Jacobian(Point::kSwingFoot, q, pis)(0, biped::kSwingHip);
  }
  out.swing_hip = q[biped::kSwingHip];
  out.swing_knee = q[biped::kSwingKnee];
  return out;
}

ToeCatchController::ToeCatchController(const biped::BipedModel& model, const gait::Gait& gait,
                                       ToeCatchConfig config, StumbleSpec spec)
    : model_(model), gait_(gait), config_(std::move(config)), spec_(spec),
      nominal_(gait, config_.nominal) {
  config_.Validate();
  final_ = FinalSwingConfiguration(model_, gait_, config_, spec_.k);
  recovery_duration_ = config_.recovery_time_fraction * gait_.step_time;
}

double ToeCatchController::PhaseAt(double s) const {
  return gait_.theta_plus + s * (gait_.theta_minus - gait_.theta_plus);
}

void ToeCatchController::OnStepStart(double, const BipedState&, const ControlContext& context) {
  mode_ = context.step_index == 0 ? Mode::kBefore : Mode::kAfter;
}

double ToeCatchController::NextSwitchPhase() const {
  switch (mode_) {
    case Mode::kBefore: return PhaseAt(config_.onset_phase);
    case Mode::kCatch: return PhaseAt(config_.release_phase);
    default: return std::numeric_limits<double>::quiet_NaN();
  }
}

void ToeCatchController::OnPhaseSwitch(double t, const BipedState& x, const ControlContext&) {
  if (mode_ == Mode::kBefore) {
    mode_ = Mode::kCatch;
    t_onset_ = t;
    onset_state_ = x;
    knee_at_onset_ = x.q[biped::kStanceKnee];
    caught_foot_ = model_.Position(biped::Point::kSwingFoot, x.q, x.prosthesis_in_stance);
    if (spec_.knee_torque) {
      held_knee_torque_ = spec_.knee_torque(t, x);
      knee_ticks_ = 1;
    }
  } else if (mode_ == Mode::kCatch) {
    mode_ = Mode::kRecovery;
    t_release_ = t;
    swing_at_release_ << x.q[biped::kSwingHip], x.q[biped::kSwingKnee];
    swing_rate_at_release_ << x.qd[biped::kSwingHip], x.qd[biped::kSwingKnee];
  }
}

double ToeCatchController::NextSwitchTime() const {
  const bool stumbling = mode_ == Mode::kCatch || mode_ == Mode::kRecovery;
  return spec_.knee_torque && stumbling
             ? t_onset_ + spec_.knee_tick * static_cast<double>(knee_ticks_)
             : std::numeric_limits<double>::quiet_NaN();
}

void ToeCatchController::OnTimeSwitch(double t, const BipedState& x, const ControlContext&) {
  held_knee_torque_ = spec_.knee_torque(t, x);
  ++knee_ticks_;
}

bool ToeCatchController::GuardEnabled(double, const BipedState&, const ControlContext&) {
  return mode_ != Mode::kCatch;  // the caught foot may touch the ground without a step
}

namespace {

// The quintic Hermite path over [0, T] from (p0, v0, zero acceleration) to (p1, v1, zero
// acceleration), at time t' = t − start; past T it continues at the rate v1.
double HermitePath(double t_rel, double T, double p0, double v0, double p1, double v1,
                   double* rate) {
  if (t_rel >= T) {
    *rate = v1;
    return p1 + v1 * (t_rel - T);
  }
  const double sigma = std::max(t_rel, 0.0) / T;
  const double s2 = sigma * sigma, s3 = s2 * sigma, s4 = s3 * sigma, s5 = s4 * sigma;
  const double h0 = 1.0 - 10.0 * s3 + 15.0 * s4 - 6.0 * s5;  // position at 0
  const double h1 = sigma - 6.0 * s3 + 8.0 * s4 - 3.0 * s5;   // rate at 0
  const double h4 = -4.0 * s3 + 7.0 * s4 - 3.0 * s5;         // rate at 1
  const double dh0 = -30.0 * s2 + 60.0 * s3 - 30.0 * s4;
  const double dh1 = 1.0 - 18.0 * s2 + 32.0 * s3 - 15.0 * s4;
  const double dh4 = -12.0 * s2 + 28.0 * s3 - 15.0 * s4;
  *rate = (p0 - p1) * dh0 / T + v0 * dh1 + v1 * dh4;
  return p0 * h0 + v0 * T * h1 + p1 * (1.0 - h0) + v1 * T * h4;
}

}  // namespace

double ToeCatchController::KneeReference(double t, double* rate) const {
  const KneeVelocityPlan& plan = *spec_.knee;
  if (mode_ == Mode::kCatch) {
    *rate = plan.during;
    return knee_at_onset_ + plan.during * (t - t_onset_);
  }
  *rate = plan.after;
  return knee_at_onset_ + plan.during * (t_release_ - t_onset_) + plan.after * (t - t_release_);
}

Torques ToeCatchController::Compute(double t, const BipedState& x, const ControlContext& context) {
  if (mode_ == Mode::kBefore || mode_ == Mode::kAfter) return nominal_.Compute(t, x, context);
  using namespace biped;
  const double theta = Phase(x.q);
  const double theta_clamped = std::clamp(theta, gait_.theta_plus, gait_.theta_minus);
  const double theta_rate = theta == theta_clamped ? PhaseRate(x.qd) : 0.0;
  const gait::GaitReference ref = gait_.ReferenceAt(theta_clamped);
  const Torques feedforward = gait_.FeedforwardAt(ref.s);

  Torques u;
  // Torso righting: with the stance femur planted, lowering q_h2 raises the torso angle
  // q_h1 one for one, so the hip torque acts on the torso error with the opposite sign.
  const double torso_rate_ref = ref.dq_dtheta[kTorso] * theta_rate;
  u[0] = feedforward[0] + config_.torso_kp * (x.q[kTorso] - ref.q[kTorso]) +
         config_.torso_kd * (x.qd[kTorso] - torso_rate_ref);

  Eigen::Vector2d leg_q, leg_qd;
  if (mode_ == Mode::kCatch) {
    const SwingLegReference hold =
        SwingLegInverseKinematics(model_, x, caught_foot_, Eigen::Vector2d::Zero());
    leg_q = hold.q;
    leg_qd = hold.qd;
  } else {
    const double elapsed = t - t_release_;
    double hip_rate = 0.0, knee_rate = 0.0;
    leg_q << HermitePath(elapsed, recovery_duration_, swing_at_release_[0],
                         swing_rate_at_release_[0], final_.swing_hip, -config_.retraction_rate,
                         &hip_rate),
        HermitePath(elapsed, recovery_duration_, swing_at_release_[1], swing_rate_at_release_[1],
                    final_.swing_knee, 0.0, &knee_rate);
    // Elevating strategy: extra knee flexion 16σ²(1−σ)²·lift mid-swing lifts the foot clear
    // of the ground (flexion is negative).
    const double sigma = std::clamp(elapsed / recovery_duration_, 0.0, 1.0);
    leg_q[1] -= config_.knee_lift * 16.0 * sigma * sigma * (1.0 - sigma) * (1.0 - sigma);
    if (sigma < 1.0) {
      knee_rate -= config_.knee_lift * 32.0 * sigma * (1.0 - sigma) * (1.0 - 2.0 * sigma) /
                   recovery_duration_;
    }
    leg_qd << hip_rate, knee_rate;
  }
  u[1] = -config_.swing_kp * (x.q[kSwingHip] - leg_q[0]) -
         config_.swing_kd * (x.qd[kSwingHip] - leg_qd[0]);
  u[2] = -config_.swing_kp * (x.q[kSwingKnee] - leg_q[1]) -
         config_.swing_kd * (x.qd[kSwingKnee] - leg_qd[1]);
  if (mode_ == Mode::kCatch) {
    u.segment<2>(1) = u.segment<2>(1).cwiseMax(-config_.hold_torque_limit)
                          .cwiseMin(config_.hold_torque_limit);
  }

  if (spec_.knee) {
    double knee_rate = 0.0;
    const double knee_ref = KneeReference(t, &knee_rate);
    u[3] = feedforward[3] - config_.knee_kp * (x.q[kStanceKnee] - knee_ref) -
           config_.knee_kd * (x.qd[kStanceKnee] - knee_rate);
  } else if (spec_.knee_torque) {
    u[3] = held_knee_torque_;
  } else if (spec_.knee_reference) {
    double knee_rate = 0.0;
    const double knee_ref = spec_.knee_reference(t, x, &knee_rate);
    u[3] = feedforward[3] - config_.knee_kp * (x.q[kStanceKnee] - knee_ref) -
           config_.knee_kd * (x.qd[kStanceKnee] - knee_rate);
  } else {
    u[3] = nominal_.Compute(t, x, context)[3];
  }
  return u.cwiseMax(-config_.torque_limit).cwiseMin(config_.torque_limit);
}

namespace {

std::string Describe(const biped::SimulationResult& result) {
  std::ostringstream out;
  out << "step " << (result.steps.empty() ? 0 : result.steps.back().index) << ": "
      << biped::ToString(result.fall_reason) << " (" << result.fall_detail << ")";
  return out.str();
}

}  // namespace

StumbleOutcome SimulateStumble(const biped::BipedModel& model, const gait::Gait& gait,
                               const ToeCatchConfig& config, const StumbleSpec& spec,
                               const StumbleRunSettings& settings) {
  TRIPRTD_THROW_UNLESS(std::isfinite(spec.k) && spec.k >= 0.0 && spec.k <= 1.0,
                       "SimulateStumble: k must be in [0, 1], got " << spec.k);
  TRIPRTD_THROW_UNLESS(settings.steps_after >= 1, "StumbleRunSettings.steps_after must be >= 1");
  TRIPRTD_THROW_UNLESS(settings.convergence_tolerance > 0,
                       "StumbleRunSettings.convergence_tolerance must be > 0");
  if (spec.knee) {
    TRIPRTD_THROW_UNLESS(std::isfinite(spec.knee->during) && std::isfinite(spec.knee->after),
                         "SimulateStumble: knee plan velocities must be finite");
  }
  if (spec.knee_torque) {
    TRIPRTD_THROW_UNLESS(std::isfinite(spec.knee_tick) && spec.knee_tick > 0.0,
                         "SimulateStumble: knee_tick must be > 0, got " << spec.knee_tick);
  }
  ToeCatchController controller(model, gait, config, spec);
  biped::SimulatorConfig sim;
  sim.max_steps = 1 + settings.steps_after;
  sim.max_time = (settings.steps_after + 4) * 3.0 * gait.step_time;
  sim.rel_tol = settings.rel_tol;
  sim.abs_tol = settings.abs_tol;
  sim.sample_interval = settings.sample_interval;
  sim.fall.nominal_step_time = gait.step_time;
  sim.fall.friction_utilisation = settings.friction_utilisation;

  BipedState x0 = gait.FixedPoint();
  x0.prosthesis_in_stance = true;  // the catch happens with the prosthesis in stance
  StumbleOutcome out;
  out.result = biped::Simulate(model, x0, &controller, sim);

  int switches = 0;
  for (const biped::Event& event : out.result.events) {
    if (event.kind != biped::EventKind::kPhaseSwitch) continue;
    (switches++ == 0 ? out.times.onset : out.times.release) = event.time;
  }
  const bool first_step_done =
      !out.result.steps.empty() && out.result.steps[0].impact_admissible &&
      !(out.result.fell() && out.result.steps.size() == 1);
  out.completed_stumble_step = switches == 2 && first_step_done;
  if (out.completed_stumble_step) {
    out.times.strike = out.result.steps[0].end_time;
    out.pre_impact = out.result.steps[0].pre_impact;
  }
  out.onset_state = controller.onset_state();
  if (out.result.fell()) {
    out.failure = Describe(out.result);
    return out;
  }
  if (out.result.status != biped::SimulationResult::Status::kCompletedSteps) {
    out.failure = "did not complete the steps (time limit)";
    return out;
  }
  const BipedState fixed = gait.FixedPoint();
  const BipedState& last = out.result.final_state;
  out.distance_to_gait = std::max((last.q - fixed.q).cwiseAbs().maxCoeff(),
                                  0.1 * (last.qd - fixed.qd).cwiseAbs().maxCoeff());
  out.recovered = out.completed_stumble_step &&
                  out.distance_to_gait <= settings.convergence_tolerance;
  if (!out.recovered) {
    std::ostringstream why;
    why << "distance to the gait " << out.distance_to_gait << " after " << settings.steps_after
        << " steps";
    out.failure = why.str();
  }
  return out;
}

}  // namespace triprtd::stumble
