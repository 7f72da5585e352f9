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

const char* ToString(CatchModel model) {
  switch (model) {
    case CatchModel::kObstacle: return "obstacle";
    case CatchModel::kTorqueHold: return "torque_hold";
  }
  return "unknown";
}

const char* ToString(FailurePhase phase) {
  switch (phase) {
    case FailurePhase::kNone: return "none";
    case FailurePhase::kCatch: return "catch";
    case FailurePhase::kSwingOver: return "swing_over";
    case FailurePhase::kImpact: return "impact";
    case FailurePhase::kLaterSteps: return "later_steps";
  }
  return "unknown";
}

void ToeCatchConfig::Validate() const {
  TRIPRTD_THROW_UNLESS(onset_phase > 0.0 && onset_phase < release_phase && release_phase < 1.0,
                       "ToeCatchConfig: need 0 < onset_phase < release_phase < 1, got "
                       "onset_phase "
                           << onset_phase << ", release_phase " << release_phase);
  TRIPRTD_THROW_UNLESS(
      std::isfinite(obstacle_height_above_toe) && obstacle_height_above_toe > 0.0,
      "ToeCatchConfig.obstacle_height_above_toe must be > 0 m, got " << obstacle_height_above_toe);
  TRIPRTD_THROW_UNLESS(
      std::isfinite(knee_ramp_time) && knee_ramp_time >= 0.0 && knee_ramp_time < 0.5,
      "ToeCatchConfig.knee_ramp_time must be in [0, 0.5) s, got " << knee_ramp_time);
  TRIPRTD_THROW_UNLESS(
      std::isfinite(lift_clearance) && lift_clearance >= 0.0 && lift_clearance < 0.5,
      "ToeCatchConfig.lift_clearance must be in [0, 0.5) m, got " << lift_clearance);
  TRIPRTD_THROW_UNLESS(
      std::isfinite(lift_time_fraction) && lift_time_fraction > 0.0 && lift_time_fraction <= 1.0,
      "ToeCatchConfig.lift_time_fraction must be in (0, 1], got " << lift_time_fraction);
  TRIPRTD_THROW_UNLESS(
      base_of_support_range >= 0.0 && base_of_support_range < 0.5,
      "ToeCatchConfig.base_of_support_range must be in [0, 0.5), got " << base_of_support_range);
  TRIPRTD_THROW_UNLESS(
      recovery_time_fraction > 0.0 && recovery_time_fraction <= 2.0,
      "ToeCatchConfig.recovery_time_fraction must be in (0, 2], got " << recovery_time_fraction);
  TRIPRTD_THROW_UNLESS(std::isfinite(knee_lift) && knee_lift >= 0.0 && knee_lift < 1.5,
                       "ToeCatchConfig.knee_lift must be in [0, 1.5) rad, got " << knee_lift);
  TRIPRTD_THROW_UNLESS(
      std::isfinite(retraction_rate) && retraction_rate >= 0.0,
      "ToeCatchConfig.retraction_rate must be finite and >= 0, got " << retraction_rate);
  for (double gain : {swing_kp, swing_kd, torso_kp, torso_kd, knee_kp, knee_kd}) {
    TRIPRTD_THROW_UNLESS(std::isfinite(gain) && gain >= 0.0,
                         "ToeCatchConfig: PD gains must be finite and >= 0, got " << gain);
  }
  TRIPRTD_THROW_UNLESS(
      std::isfinite(reaction_delay) && reaction_delay >= 0.0 && reaction_delay < 1.0,
      "ToeCatchConfig.reaction_delay must be in [0, 1) s, got " << reaction_delay);
  TRIPRTD_THROW_UNLESS(std::isfinite(final_hip_offset) && std::isfinite(final_knee_offset),
                       "ToeCatchConfig: final_hip_offset and final_knee_offset must be finite");
  TRIPRTD_THROW_UNLESS(torque_limit > 0.0 && hold_torque_limit > 0.0,
                       "ToeCatchConfig: torque_limit and hold_torque_limit must be > 0");
  nominal.Validate();
}

FinalConfiguration FinalSwingConfiguration(const biped::BipedModel& model, const gait::Gait& gait,
                                           const ToeCatchConfig& config, double k) {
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
    : model_(model),
      gait_(gait),
      config_(std::move(config)),
      spec_(std::move(spec)),
      nominal_(gait, config_.nominal) {
  config_.Validate();
  final_ = FinalSwingConfiguration(model_, gait_, config_, spec_.k);
  final_.swing_hip += config_.final_hip_offset;
  final_.swing_knee += config_.final_knee_offset;
  recovery_duration_ = config_.recovery_time_fraction * gait_.step_time;
  lift_duration_ = config_.lift_time_fraction * gait_.step_time;
  if (config_.catch_model == CatchModel::kObstacle) {
    // On the gait's own path to the onset: a face over the hip is no trip obstacle.
    const biped::Vec5 q = gait_.ReferenceAt(PhaseAt(config_.onset_phase)).q;
    const double toe = model_.Position(biped::Point::kSwingFoot, q, true).y();
    const double hip = model_.Position(biped::Point::kHip, q, true).y();
    TRIPRTD_THROW_UNLESS(toe + config_.obstacle_height_above_toe < hip,
                         "ToeCatchConfig.obstacle_height_above_toe "
                             << config_.obstacle_height_above_toe << " m puts the face's top at "
                             << toe + config_.obstacle_height_above_toe
                             << " m, above the hip at onset (" << hip << " m)");
  }
}

std::optional<biped::ObstacleFace> ToeCatchController::Obstacle() const {
  if (config_.catch_model != CatchModel::kObstacle ||
      !(mode_ == Mode::kCatch || mode_ == Mode::kRecovery)) {
    return std::nullopt;
  }
  return biped::ObstacleFace{caught_foot_.x(),
                             caught_foot_.y() + config_.obstacle_height_above_toe};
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
    case Mode::kCatch:
      return release_pending_ ? std::numeric_limits<double>::quiet_NaN()
                              : PhaseAt(config_.release_phase);
    default: return std::numeric_limits<double>::quiet_NaN();
  }
}

void ToeCatchController::OnPhaseSwitch(double t, const BipedState& x, const ControlContext&) {
  if (mode_ == Mode::kBefore) {
    mode_ = Mode::kCatch;
    caught_ = true;
    t_onset_ = t;
    onset_state_ = x;
    knee_at_onset_ = x.q[biped::kStanceKnee];
    knee_rate_at_onset_ = x.qd[biped::kStanceKnee];
    caught_foot_ = model_.Position(biped::Point::kSwingFoot, x.q, x.prosthesis_in_stance);
    if (spec_.knee_torque) {
      held_knee_torque_ = spec_.knee_torque(t, x);
      knee_ticks_ = 1;
    }
  } else if (mode_ == Mode::kCatch) {
    if (config_.reaction_delay > 0.0) {
      release_pending_ = true;  // the human reacts later (OnTimeSwitch)
      release_at_ = t + config_.reaction_delay;
    } else {
      Release(t, x);
    }
  }
}

void ToeCatchController::Release(double t, const BipedState& x) {
  mode_ = Mode::kRecovery;
  released_ = true;
  release_pending_ = false;
  t_release_ = t;
  release_state_ = x;
  StartSwing(t, x);
  toe_at_release_ = model_.Position(biped::Point::kSwingFoot, x.q, x.prosthesis_in_stance);
  toe_rate_at_release_ =
      model_.Velocity(biped::Point::kSwingFoot, x.q, x.qd, x.prosthesis_in_stance);
  lift_target_ =
      Eigen::Vector2d(caught_foot_.x(), caught_foot_.y() + config_.obstacle_height_above_toe +
                                            config_.lift_clearance);
}

void ToeCatchController::StartSwing(double t, const BipedState& x) {
  t_swing_ = t;
  // After an obstacle the trunk has pitched: the foot is placed in the world, so the hip
  // follows the swing femur's absolute angle q_h1 + q_h3, not the angle to the trunk.
  const double trunk = world_frame_swing() ? x.q[biped::kTorso] : 0.0;
  const double trunk_rate = world_frame_swing() ? x.qd[biped::kTorso] : 0.0;
  swing_at_release_ << x.q[biped::kSwingHip] + trunk, x.q[biped::kSwingKnee];
  swing_rate_at_release_ << x.qd[biped::kSwingHip] + trunk_rate, x.qd[biped::kSwingKnee];
}

double ToeCatchController::NextSwitchTime() const {
  const bool stumbling = mode_ == Mode::kCatch || mode_ == Mode::kRecovery;
  double next = std::numeric_limits<double>::quiet_NaN();
  if (spec_.knee_torque && stumbling) {
    next = t_onset_ + spec_.knee_tick * static_cast<double>(knee_ticks_);
  }
  if (mode_ == Mode::kRecovery && lifting()) {
    const double lift_end = t_release_ + lift_duration_;
    next = std::isnan(next) ? lift_end : std::min(next, lift_end);
  }
  if (mode_ == Mode::kCatch && release_pending_) {
    next = std::isnan(next) ? release_at_ : std::min(next, release_at_);
  }
  return next;
}

void ToeCatchController::OnTimeSwitch(double t, const BipedState& x, const ControlContext&) {
  constexpr double kSameTime = 1e-12;  // the simulator lands on the requested times exactly
  if (mode_ == Mode::kCatch && release_pending_ && t >= release_at_ - kSameTime) Release(t, x);
  if (mode_ == Mode::kRecovery && lifting() && t >= t_release_ + lift_duration_ - kSameTime) {
    // The toe is over the face: the swing to the final configuration starts from here.
    lifted_ = true;
    StartSwing(t, x);
  }
  if (spec_.knee_torque &&
      t >= t_onset_ + spec_.knee_tick * static_cast<double>(knee_ticks_) - kSameTime) {
    held_knee_torque_ = spec_.knee_torque(t, x);
    ++knee_ticks_;
  }
}

bool ToeCatchController::GuardEnabled(double, const BipedState&, const ControlContext&) {
  return mode_ != Mode::kCatch;  // the caught foot may touch the ground without a step
}

namespace {

// The quintic Hermite path over [0, duration] from (p0, v0, zero acceleration) to (p1, v1, zero
// acceleration), at time t' = t − start; past duration it continues at the rate v1.
double HermitePath(double t_rel, double duration, double p0, double v0, double p1, double v1,
                   double* rate) {
  if (t_rel >= duration) {
    *rate = v1;
    return p1 + v1 * (t_rel - duration);
  }
  const double sigma = std::max(t_rel, 0.0) / duration;
  const double s2 = sigma * sigma, s3 = s2 * sigma, s4 = s3 * sigma, s5 = s4 * sigma;
  const double h0 = 1.0 - 10.0 * s3 + 15.0 * s4 - 6.0 * s5;  // position at 0
  const double h1 = sigma - 6.0 * s3 + 8.0 * s4 - 3.0 * s5;  // rate at 0
  const double h4 = -4.0 * s3 + 7.0 * s4 - 3.0 * s5;         // rate at 1
  const double dh0 = -30.0 * s2 + 60.0 * s3 - 30.0 * s4;
  const double dh1 = 1.0 - 18.0 * s2 + 32.0 * s3 - 15.0 * s4;
  const double dh4 = -12.0 * s2 + 28.0 * s3 - 15.0 * s4;
  *rate = (p0 - p1) * dh0 / duration + v0 * dh1 + v1 * dh4;
  return p0 * h0 + v0 * duration * h1 + p1 * (1.0 - h0) + v1 * duration * h4;
}

// The displacement over `elapsed` of a rate that ramps linearly from v0 to v1 over `ramp`
// and stays at v1 after; *rate is the rate at `elapsed`. ramp = 0 is a step.
double RampedTravel(double elapsed, double ramp, double v0, double v1, double* rate) {
  if (elapsed >= ramp) {
    *rate = v1;
    return 0.5 * (v0 + v1) * ramp + v1 * (elapsed - ramp);
  }
  const double tau = std::max(elapsed, 0.0);
  *rate = v0 + (v1 - v0) * tau / ramp;
  return v0 * tau + 0.5 * (v1 - v0) * tau * tau / ramp;
}

}  // namespace

double ToeCatchController::KneeReference(double t, double* rate) const {
  TRIPRTD_THROW_UNLESS(spec_.knee.has_value(),
                       "ToeCatchController::KneeReference: the stumble has no knee plan");
  const KneeVelocityPlan& plan = *spec_.knee;
  const double ramp = config_.knee_ramp_time;
  // From the knee's own rate at the catch to plan.during, and at release to plan.after.
  const double v0 = ramp > 0.0 ? knee_rate_at_onset_ : plan.during;
  if (mode_ == Mode::kCatch) {
    return knee_at_onset_ + RampedTravel(t - t_onset_, ramp, v0, plan.during, rate);
  }
  double during_rate = 0.0;
  const double at_release =
      knee_at_onset_ + RampedTravel(t_release_ - t_onset_, ramp, v0, plan.during, &during_rate);
  return at_release + RampedTravel(t - t_release_, ramp, during_rate, plan.after, rate);
}

void ToeCatchController::SwingReference(double t, const BipedState& x, double theta,
                                        double theta_rate, Eigen::Vector2d* leg_q,
                                        Eigen::Vector2d* leg_qd) const {
  using namespace biped;
  const bool pis = x.prosthesis_in_stance;
  if (mode_ == Mode::kCatch) {
    Eigen::Vector2d target = caught_foot_, target_rate = Eigen::Vector2d::Zero();
    if (config_.catch_model == CatchModel::kObstacle) {
      // The human keeps swinging: toward where the toe would be in the untripped step.
      const gait::GaitReference ref = gait_.ReferenceAt(theta);
      target = model_.Position(Point::kSwingFoot, ref.q, pis);
      target_rate = model_.Jacobian(Point::kSwingFoot, ref.q, pis) * ref.dq_dtheta * theta_rate;
    }
    const SwingLegReference ik = SwingLegInverseKinematics(model_, x, target, target_rate);
    *leg_q = ik.q;
    *leg_qd = ik.qd;
    return;
  }
  if (lifting()) {
    // The toe up the face to above its top edge (a quintic path from the toe's velocity at
    // release, at rest at the end).
    const double elapsed = t - t_release_;
    Eigen::Vector2d target, target_rate;
    for (int i = 0; i < 2; ++i) {
      target[i] = HermitePath(elapsed, lift_duration_, toe_at_release_[i], toe_rate_at_release_[i],
                              lift_target_[i], 0.0, &target_rate[i]);
    }
    const SwingLegReference ik = SwingLegInverseKinematics(model_, x, target, target_rate);
    *leg_q = ik.q;
    *leg_qd = ik.qd;
    return;
  }
  const double elapsed = t - t_swing_;
  double hip_rate = 0.0, knee_rate = 0.0;
  // The final swing femur angle, to the trunk or (world_frame_swing) absolute with the trunk
  // as the gait has it at heel strike.
  const double trunk = world_frame_swing() ? x.q[kTorso] : 0.0;
  const double trunk_rate = world_frame_swing() ? x.qd[kTorso] : 0.0;
  const double final_hip =
      final_.swing_hip +
      (world_frame_swing() ? gait_.ReferenceAt(gait_.theta_minus).q[kTorso] : 0.0);
  *leg_q << HermitePath(elapsed, recovery_duration_, swing_at_release_[0],
                        swing_rate_at_release_[0], final_hip, -config_.retraction_rate, &hip_rate) -
                trunk,
      HermitePath(elapsed, recovery_duration_, swing_at_release_[1], swing_rate_at_release_[1],
                  final_.swing_knee, 0.0, &knee_rate);
  // Elevating strategy: extra knee flexion 16σ²(1−σ)²·lift mid-swing lifts the foot clear
  // of the ground (flexion is negative).
  const double sigma = std::clamp(elapsed / recovery_duration_, 0.0, 1.0);
  (*leg_q)[1] -= config_.knee_lift * 16.0 * sigma * sigma * (1.0 - sigma) * (1.0 - sigma);
  if (sigma < 1.0) {
    knee_rate -=
        config_.knee_lift * 32.0 * sigma * (1.0 - sigma) * (1.0 - 2.0 * sigma) / recovery_duration_;
  }
  *leg_qd << hip_rate - trunk_rate, knee_rate;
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
  SwingReference(t, x, theta_clamped, theta_rate, &leg_q, &leg_qd);
  u[1] = -config_.swing_kp * (x.q[kSwingHip] - leg_q[0]) -
         config_.swing_kd * (x.qd[kSwingHip] - leg_qd[0]);
  u[2] = -config_.swing_kp * (x.q[kSwingKnee] - leg_q[1]) -
         config_.swing_kd * (x.qd[kSwingKnee] - leg_qd[1]);
  if (mode_ == Mode::kCatch) {
    u.segment<2>(1) =
        u.segment<2>(1).cwiseMax(-config_.hold_torque_limit).cwiseMin(config_.hold_torque_limit);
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

// Which part of the stumble a fall belongs to: the catch (before release), the swing over
// the obstacle to the landing, the stumble heel strike itself, or the nominal steps after.
FailurePhase PhaseOfFall(const biped::SimulationResult& result, int phase_switches) {
  if (result.steps.size() > 1) return FailurePhase::kLaterSteps;
  if (result.fall_reason == biped::FallReason::kLandedBehindObstacle ||
      result.fall_detail.starts_with("impact:")) {
    return FailurePhase::kImpact;
  }
  return phase_switches < 2 ? FailurePhase::kCatch : FailurePhase::kSwingOver;
}

}  // namespace

biped::SimulatorConfig SimulatorConfigFor(const gait::Gait& gait,
                                          const StumbleRunSettings& settings, int steps) {
  biped::SimulatorConfig sim;
  sim.max_steps = steps;
  sim.max_time = 3.0 * gait.step_time * steps;
  sim.rel_tol = settings.rel_tol;
  sim.abs_tol = settings.abs_tol;
  sim.sample_interval = settings.sample_interval;
  sim.fall.nominal_step_time = gait.step_time;
  sim.fall.friction_utilisation = settings.friction_utilisation;
  sim.fall.check_stance_contact = settings.strict_contact;
  sim.fall.check_impact_admissibility = settings.strict_contact;
  return sim;
}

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
  biped::SimulatorConfig sim = SimulatorConfigFor(gait, settings, 1 + settings.steps_after);
  sim.max_time = (settings.steps_after + 4) * 3.0 * gait.step_time;

  BipedState x0 = settings.start.value_or(gait.FixedPoint());
  TRIPRTD_THROW_UNLESS(x0.q.allFinite() && x0.qd.allFinite(),
                       "StumbleRunSettings.start must be finite");
  x0.prosthesis_in_stance = true;  // the catch happens with the prosthesis in stance
  StumbleOutcome out;
  out.result = biped::Simulate(model, x0, &controller, sim);

  // The catch and the release (a held-out human's reaction delay releases on a time switch).
  const int switches =
      static_cast<int>(controller.caught()) + static_cast<int>(controller.released());
  out.times.onset = controller.onset_time();
  out.times.release = controller.release_time();
  const bool first_step_done = !out.result.steps.empty() && out.result.steps[0].impact_admissible &&
                               !(out.result.fell() && out.result.steps.size() == 1);
  out.completed_stumble_step = switches == 2 && first_step_done;
  if (out.completed_stumble_step) {
    out.times.strike = out.result.steps[0].end_time;
    out.pre_impact = out.result.steps[0].pre_impact;
  }
  out.onset_state = controller.onset_state();
  out.release_state = controller.release_state();
  if (out.result.fell()) {
    out.failure = Describe(out.result);
    out.failure_phase = PhaseOfFall(out.result, switches);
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
  out.recovered =
      out.completed_stumble_step && out.distance_to_gait <= settings.convergence_tolerance;
  if (!out.recovered) {
    out.failure_phase = FailurePhase::kLaterSteps;
    std::ostringstream why;
    why << "distance to the gait " << out.distance_to_gait << " after " << settings.steps_after
        << " steps";
    out.failure = why.str();
  }
  return out;
}

}  // namespace triprtd::stumble
