#pragma once
/// The simulated toe catch and the human's recovery (DESIGN.md §3, the paper's Sec. III-B).
///
/// One walking step of a gait, prosthesis in stance, runs in four modes:
///   before   s < onset: the nominal phase-based controller;
///   catch    onset ≤ s < release (θ-range 60–80 %), the heel-strike guard masked, swing hip
///            and knee torques bounded by hold_torque_limit. What stops the foot is the catch
///            model:
///              kObstacle    a vertical face placed at the toe at onset, its top
///                           obstacle_height_above_toe above it (biped/toe_obstacle.h):
///                           the face stops the toe with a plastic impulse and holds it with
///                           a one-sided force while the human, unaware for now, keeps
///                           swinging — the swing leg tracks the inverse kinematics of the
///                           toe's path in the untripped gait (hold_torque_limit is the
///                           human's strength, and the face, not the torques, stops the toe);
///              kTorqueHold  no obstacle: the swing leg tracks the inverse kinematics of
///                           the caught point, and the bounded hold alone stops the foot (a
///                           small bound slows it; 100 N·m pins it by internal torques);
///   recovery s ≥ release until heel strike (kObstacle: first the toe is lifted over the
///            face — the inverse kinematics of a quintic path from the toe to
///            lift_clearance above the top edge, over lift_time_fraction of the step time):
///            the swing hip and knee move by quintic Hermite paths (continuing their velocities at
///            release, arriving at rest) to final configuration k — the gait's heel-strike swing
///            leg rotated about the hip so the step is L·(1 + r(2k − 1)) long (k = 0 narrowest, 1
///            widest base of support) — and hold it until the body falls onto the foot;
///   after    every later step: the nominal phase-based controller on all joints.
/// During catch and recovery the stance hip keeps the torso on the gait's torso reference
/// (torso righting), and the prosthetic stance knee tracks a reference whose velocity is one
/// scalar during the catch and another after it (a KneeVelocityPlan), or — the paper's
/// comparison — the gait's nominal phase-based knee reference.

#include <functional>
#include <optional>
#include <string>

#include "triprtd/biped/hybrid_simulator.h"
#include "triprtd/gait/gait.h"
#include "triprtd/gait/phase_controller.h"

namespace triprtd::stumble {

/// What stops the caught foot (see above).
enum class CatchModel { kObstacle, kTorqueHold };
const char* ToString(CatchModel model);

struct ToeCatchConfig {
  CatchModel catch_model = CatchModel::kObstacle;
  /// kObstacle: height of the face's top above the toe at onset [m], > 0; the face must stay
  /// below the hip.
  double obstacle_height_above_toe = 0.03;
  /// kObstacle: the toe is lifted to this height above the face's top before the swing [m].
  double lift_clearance = 0.02;
  /// kObstacle: the lift's duration as a fraction of the gait's step time [-], > 0.
  double lift_time_fraction = 0.1;
  double onset_phase = 0.6;    ///< s at which the foot is caught [-]
  double release_phase = 0.8;  ///< s at which it is released [-]
  /// Half-range r of the final step length around the gait's: L·(1 + r(2k − 1)) [-].
  double base_of_support_range = 0.15;
  /// Duration of the swing to the final configuration after release, as a fraction of the
  /// gait's step time [-].
  double recovery_time_fraction = 0.25;
  /// Extra swing-knee flexion at mid-swing, so the foot clears the ground [rad].
  double knee_lift = 0.0;
  /// The swing hip arrives at the final configuration rotating backward at this rate and
  /// keeps it until contact (leg retraction, as in human walking: it slows the foot relative
  /// to the ground, which keeps the heel-strike impulse inside the friction cone) [rad/s].
  double retraction_rate = 1.0;
  /// Swing hip/knee torque bound while caught [N·m]: the human's strength (kObstacle), or
  /// the hold itself (kTorqueHold).
  double hold_torque_limit = 100;
  double swing_kp = 1500, swing_kd = 60;  ///< swing hip/knee PD on the IK reference
  double torso_kp = 1500, torso_kd = 60;  ///< stance hip torso righting
  double knee_kp = 1500, knee_kd = 60;    ///< prosthetic stance knee on its reference
  /// A KneeVelocityPlan's rate changes (the knee's own rate → during at the catch, during →
  /// after at release) ramp linearly over this time instead of stepping [s], >= 0. A step
  /// through the stiff PD is a torque step that the stance foot's friction may not carry.
  double knee_ramp_time = 0.0;
  double torque_limit = 100;            ///< every joint [N·m]
  gait::PhaseControllerConfig nominal;  ///< before the catch and after the stumble step
  /// Held-out humans only (human_variant.h; the library, the fits and the labelling of the
  /// target sets leave both at 0): the release comes this long after s reaches release_phase
  /// [s], >= 0, and the final configuration is offset by (hip, knee) [rad].
  double reaction_delay = 0.0;
  double final_hip_offset = 0.0, final_knee_offset = 0.0;
  /// Throws ContractViolation naming the bad field.
  void Validate() const;
};

/// The prosthetic stance-knee reference velocities of one recovery [rad/s].
struct KneeVelocityPlan {
  double during = 0;  ///< from onset to release
  double after = 0;   ///< from release to heel strike
};

/// The human's final configuration k: swing hip and knee at heel strike, and the step length
/// it is designed for (the gait's heel-strike posture with the swing leg rotated about the
/// hip to cover half the change of step length; the stance leg covers the other half).
struct FinalConfiguration {
  double swing_hip = 0, swing_knee = 0;  ///< q_h3, q_h4 [rad]
  double step_length = 0;                ///< [m]
};
/// Throws ContractViolation for k outside [0, 1].
FinalConfiguration FinalSwingConfiguration(const biped::BipedModel& model, const gait::Gait& gait,
                                           const ToeCatchConfig& config, double k);

/// One stumble: how the prosthetic knee behaves through it.
struct StumbleSpec {
  double k = 0.5;  ///< the human's final configuration, [0, 1]
  /// The knee plan; nullopt (and no knee_reference) = the nominal phase-based knee (the
  /// paper's baseline).
  std::optional<KneeVelocityPlan> knee;
  /// Instead of a plan: a reference from the catch to heel strike, returning q_p,ref [rad] and
  /// setting *rate to q̇_p,ref [rad/s] at (t, x) — how a planner's trajectory q̃_p(τ; k_p*) is
  /// tracked by the same PD (eq. 8). Used when `knee` is nullopt.
  std::function<double(double t, const biped::BipedState& x, double* rate)> knee_reference;
  /// Instead of both: the knee as a sampled-data controller (an embedded tracker, or one
  /// across DDS) from the catch to heel strike — asked for a torque at the catch and every
  /// `knee_tick` seconds after with the exact state there; the torque is held in between
  /// (the simulator cuts its steps at the ticks, biped::Controller::NextSwitchTime).
  std::function<double(double t, const biped::BipedState& x)> knee_torque;
  double knee_tick = 1e-3;  ///< [s], > 0 when knee_torque is set

  static StumbleSpec Planned(double k, std::optional<KneeVelocityPlan> plan) {
    StumbleSpec s;
    s.k = k;
    s.knee = plan;
    return s;
  }
  static StumbleSpec Nominal(double k) { return Planned(k, std::nullopt); }
  static StumbleSpec Tracking(double k, decltype(knee_reference) reference) {
    StumbleSpec s;
    s.k = k;
    s.knee_reference = std::move(reference);
    return s;
  }
  static StumbleSpec Sampled(double k, decltype(knee_torque) torque, double tick) {
    StumbleSpec s;
    s.k = k;
    s.knee_torque = std::move(torque);
    s.knee_tick = tick;
    return s;
  }
};

class ToeCatchController final : public biped::Controller {
 public:
  enum class Mode { kBefore, kCatch, kRecovery, kAfter };

  /// `model` and `gait` must outlive the controller.
  ToeCatchController(const biped::BipedModel& model, const gait::Gait& gait, ToeCatchConfig config,
                     StumbleSpec spec);

  biped::Torques Compute(double t, const biped::BipedState& x,
                         const biped::ControlContext& context) override;
  bool GuardEnabled(double t, const biped::BipedState& x,
                    const biped::ControlContext& context) override;
  void OnStepStart(double t, const biped::BipedState& x,
                   const biped::ControlContext& context) override;
  double NextSwitchPhase() const override;
  void OnPhaseSwitch(double t, const biped::BipedState& x,
                     const biped::ControlContext& context) override;
  double NextSwitchTime() const override;
  void OnTimeSwitch(double t, const biped::BipedState& x,
                    const biped::ControlContext& context) override;
  /// kObstacle, from the catch to the stumble step's heel strike: the face at the caught toe.
  std::optional<biped::ObstacleFace> Obstacle() const override;

  Mode mode() const { return mode_; }
  /// Whether the catch / the release has happened, and when [s].
  bool caught() const { return caught_; }
  bool released() const { return released_; }
  double onset_time() const { return t_onset_; }
  double release_time() const { return t_release_; }
  /// The state at the catch (valid once the catch has begun).
  const biped::BipedState& onset_state() const { return onset_state_; }
  const FinalConfiguration& final_configuration() const { return final_; }
  /// The state at release (valid once the recovery has begun).
  const biped::BipedState& release_state() const { return release_state_; }

 private:
  double PhaseAt(double s) const;
  void Release(double t, const biped::BipedState& x);
  double KneeReference(double t, double* rate) const;
  bool lifting() const { return config_.catch_model == CatchModel::kObstacle && !lifted_; }
  bool world_frame_swing() const { return config_.catch_model == CatchModel::kObstacle; }
  void StartSwing(double t, const biped::BipedState& x);
  // The swing leg's joint reference (q_h3, q_h4) and rates in catch and recovery.
  void SwingReference(double t, const biped::BipedState& x, double theta, double theta_rate,
                      Eigen::Vector2d* q, Eigen::Vector2d* qd) const;

  const biped::BipedModel& model_;
  const gait::Gait& gait_;
  ToeCatchConfig config_;
  StumbleSpec spec_;
  gait::PhaseController nominal_;
  Mode mode_ = Mode::kBefore;
  double t_onset_ = 0, t_release_ = 0;
  bool caught_ = false, released_ = false;
  // With a reaction delay: s has reached release_phase and the release comes at release_at_.
  bool release_pending_ = false;
  double release_at_ = 0;
  double knee_at_onset_ = 0, knee_rate_at_onset_ = 0;
  biped::BipedState onset_state_, release_state_;
  Eigen::Vector2d caught_foot_ = Eigen::Vector2d::Zero();
  // Where the joint-space swing to the final configuration starts: at release, or, after an
  // obstacle, when the toe has been lifted over it.
  double t_swing_ = 0;
  Eigen::Vector2d swing_at_release_ = Eigen::Vector2d::Zero();       // (q_h3, q_h4)
  Eigen::Vector2d swing_rate_at_release_ = Eigen::Vector2d::Zero();  // their rates
  bool lifted_ = false;                                              // kObstacle: the lift is over
  double lift_duration_ = 0;                                         // [s]
  Eigen::Vector2d toe_at_release_ = Eigen::Vector2d::Zero(),
                  toe_rate_at_release_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d lift_target_ = Eigen::Vector2d::Zero();  // above the face's top
  FinalConfiguration final_;
  double recovery_duration_ = 0;
  double held_knee_torque_ = 0;  // the sampled knee's torque since its last tick [N·m]
  long knee_ticks_ = 0;          // ticks taken since the catch
};

/// Times of the stumble step, from the simulator's events [s].
struct StumbleTimes {
  double onset = 0, release = 0, strike = 0;
};

/// Where a stumble that did not recover went wrong.
enum class FailurePhase { kNone, kCatch, kSwingOver, kImpact, kLaterSteps };
const char* ToString(FailurePhase phase);

struct StumbleOutcome {
  biped::SimulationResult result;       ///< the whole run: stumble step, then the nominal steps
  bool completed_stumble_step = false;  ///< the stumble step ended in an admissible heel strike
  StumbleTimes times;
  biped::BipedState onset_state;    ///< at the catch [rad, rad/s]
  biped::BipedState release_state;  ///< at release (the trunk pitch there: q_h1)
  biped::BipedState pre_impact;     ///< at the stumble step's heel strike
  bool recovered = false;           ///< no fall, and back on the gait (below)
  /// Max over the coordinates of |q − q*| [rad] and 0.1·|q̇ − q̇*| [rad/s] at the last
  /// post-impact state, against the gait's fixed point.
  double distance_to_gait = 0;
  std::string failure;  ///< why it did not recover (empty if it did)
  FailurePhase failure_phase = FailurePhase::kNone;
};

struct StumbleRunSettings {
  int steps_after = 10;                 ///< nominal steps walked after the stumble step
  double convergence_tolerance = 0.02;  ///< distance_to_gait that counts as recovered
  double sample_interval = 0.0;         ///< > 0: keep samples (for fits and plots) [s]
  /// Fraction of μ the stance foot may use during the stumble step and after (see
  /// FallCriteria::friction_utilisation).
  double friction_utilisation = 1.0;
  /// The project's contact physics: the stance foot unilateral and inside the friction cone,
  /// impulses admissible. false only for the "paper physics" comparison (a stance foot held
  /// bilaterally, as in the authors' simulator, which computes no ground force).
  bool strict_contact = true;
  /// The state the stumble step starts from (post-impact, prosthesis in stance); none: the
  /// gait's fixed point. Perturbed onsets (experiment/onset.h) start elsewhere.
  std::optional<biped::BipedState> start;
  double rel_tol = 1e-8, abs_tol = 1e-8;
};

/// The simulator settings of `steps` steps of `gait` under the run's contact physics and
/// tolerances (each step allowed 3× the gait's step time, plus 4 steps' slack for a stumble).
biped::SimulatorConfig SimulatorConfigFor(const gait::Gait& gait,
                                          const StumbleRunSettings& settings, int steps);

/// Walks one step of `gait` from its fixed point (or settings.start), catches the toe, recovers per
/// `spec`, then walks `steps_after` nominal steps. Throws ContractViolation for k ∉ [0, 1] or bad
/// settings.
StumbleOutcome SimulateStumble(const biped::BipedModel& model, const gait::Gait& gait,
                               const ToeCatchConfig& config, const StumbleSpec& spec,
                               const StumbleRunSettings& settings);

}  // namespace triprtd::stumble
