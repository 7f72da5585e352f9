#include "triprtd/biped/hybrid_simulator.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <sstream>

#include <boost/math/tools/toms748_solve.hpp>
#include <boost/numeric/odeint.hpp>

#include "triprtd/biped/phase.h"
#include "triprtd/common/check.h"

namespace triprtd::biped {
namespace {

namespace odeint = boost::numeric::odeint;
using OdeState = std::array<double, kNx>;

OdeState Pack(const BipedState& s) {
  OdeState out;
  for (int i = 0; i < kNq; ++i) {
    out[i] = s.q[i];
    out[kNq + i] = s.qd[i];
  }
  return out;
}

BipedState Unpack(const OdeState& x, bool prosthesis_in_stance) {
  BipedState s;
  for (int i = 0; i < kNq; ++i) {
    s.q[i] = x[i];
    s.qd[i] = x[kNq + i];
  }
  s.prosthesis_in_stance = prosthesis_in_stance;
  return s;
}

bool AllFinite(const OdeState& x) {
  for (double v : x) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

// The last evaluation of the vector field. Dormand–Prince's final stage is evaluated at the
// accepted point (FSAL), so the per-step checks can reuse it instead of re-evaluating.
struct LastEvaluation {
  double t = std::numeric_limits<double>::quiet_NaN();
  OdeState x{};
  Torques u = Torques::Zero();
  Vec5 qdd = Vec5::Zero();
  double toe_force = 0.0;  // λx while the toe is against an obstacle, else 0
};

// q̈ and the toe force under u: free single support, or with the toe held against a face.
Vec5 Accelerations(const BipedModel& model, const BipedState& s, const Torques& u, bool toe_contact,
                   double* toe_force) {
  if (!toe_contact) {
    *toe_force = 0.0;
    return model.ForwardDynamics(s.q, s.qd, u, s.prosthesis_in_stance);
  }
  const ToeContactDynamics held =
      ConstrainedToeDynamics(model, s.q, s.qd, u, s.prosthesis_in_stance);
  *toe_force = held.force_x;
  return held.qdd;
}

// The single-support vector field under a controller; counts evaluations.
struct SingleSupportField {
  const BipedModel* model;
  Controller* controller;
  const ControlContext* context;
  bool prosthesis_in_stance;
  long* evaluations;
  LastEvaluation* last = nullptr;
  bool toe_contact = false;  // the swing toe is held against an obstacle's face

  void operator()(const OdeState& x, OdeState& dxdt, double t) const {
    ++*evaluations;
    const BipedState s = Unpack(x, prosthesis_in_stance);
    const Torques u = controller->Compute(t, s, *context);
    double toe_force = 0.0;
    const Vec5 qdd = Accelerations(*model, s, u, toe_contact, &toe_force);
    for (int i = 0; i < kNq; ++i) {
      dxdt[i] = x[kNq + i];
      dxdt[kNq + i] = qdd[i];
    }
    if (last != nullptr) *last = LastEvaluation{t, x, u, qdd, toe_force};
  }
};

using Stepper = odeint::runge_kutta_dopri5<OdeState>;
using DenseStepper = odeint::result_of::make_dense_output<Stepper>::type;

std::string Fmt(double v) {
  std::ostringstream out;
  out.precision(6);
  out << v;
  return out.str();
}

class Run {
 public:
  Run(const BipedModel& model, Controller* controller, const SimulatorConfig& config)
      : model_(model),
        controller_(controller),
        config_(config),
        dense_(
            odeint::make_dense_output(config.abs_tol, config.rel_tol, config.max_dt, Stepper())) {}

  SimulationResult Execute(const BipedState& x0, double t0) {
    pis_ = x0.prosthesis_in_stance;
    BeginStep(x0, t0);
    t0_ = t0;
    RecordSample(t0, x0);
    next_sample_index_ = 1;

    while (true) {
      const SingleSupportField field{
          &model_,           controller_, &context_, pis_, &result_.rhs_evaluations,
          &last_evaluation_, toe_contact_};
      const std::pair<double, double> interval = dense_.do_step(field);
      ++result_.integrator_steps;
      const double t_old = interval.first;
      const double t_new = interval.second;
      const OdeState& x_new = dense_.current_state();

      if (!AllFinite(x_new)) {
        return FallAt(last_good_time_, last_good_, FallReason::kIntegratorFailure,
                      "state became non-finite after t = " + Fmt(last_good_time_) +
                          " s (controller or dynamics returned NaN/inf)");
      }
      if (t_new - t_old < config_.min_dt) {
        return FallAt(last_good_time_, last_good_, FallReason::kIntegratorFailure,
                      "step size collapsed to " + Fmt(t_new - t_old) + " s");
      }

      // A controller mode switch or a control tick inside this step: the step is cut there.
      // The checks below run on [t_old, t_end] (a heel strike or fall before the switch wins),
      // then the switch is applied and the integrator restarts, so one integrator step only
      // ever sees one control law and one held input.
      double t_end = t_new;
      enum class Switch { kNone, kPhase, kTime, kObstacle } pending = Switch::kNone;
      if (const double t_tick = controller_->NextSwitchTime(); std::isfinite(t_tick) &&
                                                               t_tick > t_old && t_tick <= t_new &&
                                                               t_tick <= config_.max_time) {
        t_end = t_tick;
        pending = Switch::kTime;
      }
      const double theta_switch = controller_->NextSwitchPhase();
      if (std::isfinite(theta_switch) && theta_old_ < theta_switch &&
          Phase(Unpack(x_new, pis_).q) >= theta_switch) {
        const double t_phase = LocatePhase(t_old, t_new, theta_switch);
        if (t_phase <= t_end) {
          t_end = t_phase;
          pending = Switch::kPhase;
        }
      }
      // The toe meeting, leaving or clearing the obstacle's face is a switch of the dynamics.
      if (const std::optional<ObstacleEvent> event = NextObstacleEvent(t_old, t_end); event) {
        t_end = event->t;
        pending = Switch::kObstacle;
        obstacle_event_ = *event;
      }
      OdeState x_cut;
      if (pending != Switch::kNone) dense_.calc_state(t_end, x_cut);
      const OdeState& x_end = pending == Switch::kNone ? x_new : x_cut;

      const BipedState s_new = Unpack(x_end, pis_);
      theta_old_ = Phase(s_new.q);
      // The contact checks need u and q̈ at the accepted point: reuse the FSAL evaluation
      // when it is exactly there (odeint keeps its own copy private), else evaluate.
      Torques u_new;
      Vec5 qdd_new;
      double toe_force_new = 0.0;
      if (last_evaluation_.t == t_end && last_evaluation_.x == x_end) {
        u_new = last_evaluation_.u;
        qdd_new = last_evaluation_.qdd;
        toe_force_new = last_evaluation_.toe_force;
      } else {
        u_new = controller_->Compute(t_end, s_new, context_);
        qdd_new = Accelerations(model_, s_new, u_new, toe_contact_, &toe_force_new);
      }
      BipedModel::SupportCheck support = model_.EvaluateSupport(s_new.q, s_new.qd, qdd_new, pis_);
      // The face pushes the toe: the stance foot carries the rest of the momentum change.
      support.ground_reaction.x() -= toe_force_new;
      if (toe_contact_) LogContact(s_new, toe_force_new, support.ground_reaction);
      const double h_new = support.swing_foot.y();
      // Heel strike: bracketed sign change of the swing-foot height while the guard is on.
      const bool guard_on = t_end - context_.step_start_time >= config_.guard_min_step_time &&
                            controller_->GuardEnabled(t_end, s_new, context_);
      if (guard_on && h_old_ > 0.0 && h_new <= 0.0) {
        const double t_hit = LocateGuard(t_old, t_end, h_old_, h_new);
        RecordSamplesUpTo(t_hit, /*inclusive=*/false);
        if (std::optional<SimulationResult> done = HeelStrike(t_hit); done) return *done;
        continue;
      }
      if (!guard_on && h_new < -config_.fall.scuff_depth) {
        return Fall(t_end, FallReason::kSwingFootScuff,
                    "swing foot " + Fmt(-h_new) + " m below ground while the guard is masked");
      }
      h_old_ = h_new;

      if (t_end >= config_.max_time) {
        RecordSamplesUpTo(config_.max_time, /*inclusive=*/true);
        OdeState x_last;
        dense_.calc_state(config_.max_time, x_last);
        FinishAt(config_.max_time, Unpack(x_last, pis_), SimulationResult::Status::kTimeLimit);
        result_.events.push_back({config_.max_time, EventKind::kTimeLimit, ""});
        return std::move(result_);
      }
      // A sample exactly at a switch is taken after it, under the new law.
      RecordSamplesUpTo(t_end, /*inclusive=*/pending == Switch::kNone);
      if (std::optional<SimulationResult> fell = CheckFall(t_end, s_new, u_new, support); fell) {
        return *fell;
      }
      last_good_ = s_new;
      last_good_time_ = t_end;
      if (pending == Switch::kNone) continue;
      BipedState restart = s_new;
      if (pending == Switch::kPhase) {
        controller_->OnPhaseSwitch(t_end, s_new, context_);
        result_.events.push_back(
            {t_end, EventKind::kPhaseSwitch, "theta " + Fmt(theta_switch) + " rad"});
        PlaceObstacle();
        if (face_ && !toe_contact_ && !result_.obstacle.cleared && ToeAtFace(s_new)) {
          if (std::optional<SimulationResult> fell = ToeImpact(t_end, &restart); fell) return *fell;
        }
      } else if (pending == Switch::kTime) {
        controller_->OnTimeSwitch(t_end, s_new, context_);
      } else if (std::optional<SimulationResult> fell = ApplyObstacleEvent(t_end, &restart); fell) {
        return *fell;
      }
      // A switch may change the torques at once (a new control mode, a new held knee torque,
      // the impact's new velocities): the face cannot pull, so a toe it would have to hold
      // leaves it right here.
      if (toe_contact_) {
        double force = 0.0;
        Accelerations(model_, restart, controller_->Compute(t_end, restart, context_), true,
                      &force);
        if (force > 0.0) LeaveFace(t_end, false);
      }
      dense_.initialize(Pack(restart), t_end, std::min(config_.initial_dt, config_.max_dt));
    }
  }

 private:
  void BeginStep(const BipedState& x, double t) {
    context_.step_start_time = t;
    context_.step_index = static_cast<int>(result_.steps.size());
    current_ = StepRecord{};
    current_.index = context_.step_index;
    current_.prosthesis_in_stance = x.prosthesis_in_stance;
    current_.start_time = t;
    current_.start_state = x;
    controller_->OnStepStart(t, x, context_);
    face_.reset();
    toe_contact_ = false;
    PlaceObstacle();
    {
      const Torques u = controller_->Compute(t, x, context_);
      const Vec5 qdd = model_.ForwardDynamics(x.q, x.qd, u, pis_);
      current_.min_normal_force = model_.StanceGroundReaction(x.q, x.qd, qdd, pis_).y();
    }
    h_old_ = SwingFootHeight(model_, x.q, pis_);
    theta_old_ = Phase(x.q);
    last_good_ = x;
    last_good_time_ = t;
    dense_.initialize(Pack(x), t, std::min(config_.initial_dt, config_.max_dt));
  }

  double HeightAt(double t) {
    OdeState x;
    dense_.calc_state(t, x);
    return SwingFootHeight(model_, Unpack(x, pis_).q, pis_);
  }

  double LocateGuard(double t_lo, double t_hi, double h_lo, double h_hi) {
    if (h_hi == 0.0) return t_hi;
    std::uintmax_t max_iter = 100;
    const auto bracket = boost::math::tools::toms748_solve(
        [this](double t) { return HeightAt(t); }, t_lo, t_hi, h_lo, h_hi,
        boost::math::tools::eps_tolerance<double>(50), max_iter);
    // Take the bracket end with the smaller residual (the event lies between them).
    const double a = bracket.first, b = bracket.second;
    return std::abs(HeightAt(a)) <= std::abs(HeightAt(b)) ? a : b;
  }

  // The time in [t_lo, t_hi] at which θ(t) crosses theta_switch (bracketed by the caller).
  double LocatePhase(double t_lo, double t_hi, double theta_switch) {
    auto f = [this, theta_switch](double t) {
      OdeState x;
      dense_.calc_state(t, x);
      return Phase(Unpack(x, pis_).q) - theta_switch;
    };
    const double f_lo = f(t_lo), f_hi = f(t_hi);
    if (f_lo >= 0.0) return t_lo;
    if (f_hi == 0.0) return t_hi;
    std::uintmax_t max_iter = 100;
    const auto bracket = boost::math::tools::toms748_solve(
        f, t_lo, t_hi, f_lo, f_hi, boost::math::tools::eps_tolerance<double>(50), max_iter);
    return bracket.second;  // θ ≥ theta_switch there: the new mode starts past the crossing
  }

  std::optional<SimulationResult> HeelStrike(double t_hit) {
    OdeState x_hit;
    dense_.calc_state(t_hit, x_hit);
    const BipedState pre = Unpack(x_hit, pis_);
    const Vec2 foot = model_.Position(Point::kSwingFoot, pre.q, pis_);
    const double foot_vy = SwingFootVerticalVelocity(model_, pre.q, pre.qd, pis_);
    current_.end_time = t_hit;
    current_.pre_impact = pre;
    current_.guard_residual = foot.y();
    current_.step_length = foot.x();
    if (std::abs(foot.y()) > config_.guard_tolerance) {
      return Fall(t_hit, FallReason::kIntegratorFailure,
                  "heel-strike root not resolved: |height| = " + Fmt(std::abs(foot.y())) + " m");
    }
    if (foot.x() <= 0.0) {
      return Fall(t_hit, FallReason::kSwingFootScuff,
                  "swing foot touched down behind the stance foot (x = " + Fmt(foot.x()) + " m)");
    }
    if (foot_vy >= 0.0) {
      return Fall(t_hit, FallReason::kSwingFootScuff,
                  "swing foot contact without downward velocity");
    }
    if (toe_contact_) {  // a toe slid down the face onto the ground: the contact ends here
      result_.obstacle.contact_time += t_hit - contact_start_;
      toe_contact_ = false;
    }
    if (face_ && !result_.obstacle.cleared &&
        model_.Position(Point::kSwingFoot, pre.q, pis_).x() <= face_->x) {
      return Fall(t_hit, FallReason::kLandedBehindObstacle,
                  "the swing foot landed at the obstacle's face without clearing it");
    }
    const ImpactResult impact = ApplyImpact(model_, pre);
    current_.post_impact = impact.post;
    current_.impulse = impact.impulse;
    current_.impact_admissible = impact.admissible() || !config_.fall.check_impact_admissibility;
    if (!current_.impact_admissible) {
      std::string why;
      auto add = [&why](const std::string& part) { why += (why.empty() ? "" : "; ") + part; };
      if (!impact.normal_impulse_positive)
        add("normal impulse " + Fmt(impact.impulse.y()) + " <= 0");
      if (!impact.within_friction_cone) add("impulse outside the friction cone");
      if (!impact.old_stance_lifts_off) add("old stance foot does not lift off");
      return Fall(t_hit, FallReason::kInadmissibleContact, "impact: " + why);
    }
    result_.events.push_back(
        {t_hit, EventKind::kHeelStrike,
         "step " + std::to_string(current_.index) + ", length " + Fmt(foot.x()) + " m"});
    result_.steps.push_back(current_);
    stance_foot_x_ += foot.x();
    pis_ = impact.post.prosthesis_in_stance;
    if (static_cast<int>(result_.steps.size()) >= config_.max_steps) {
      FinishAt(t_hit, impact.post, SimulationResult::Status::kCompletedSteps);
      result_.events.push_back({t_hit, EventKind::kStepLimit, ""});
      context_.step_index = static_cast<int>(result_.steps.size());  // the post-impact sample
      RecordSample(t_hit, impact.post);                              // opens the next step

      return std::move(result_);
    }
    BeginStep(impact.post, t_hit);
    return std::nullopt;
  }

  std::optional<SimulationResult> CheckFall(double t, const BipedState& s, const Torques& u,
                                            const BipedModel::SupportCheck& support) {
    const FallCriteria& f = config_.fall;
    const double time_in_step = t - context_.step_start_time;
    const double hip_height = support.hip.y();
    if (hip_height < f.min_hip_height) {
      return Fall(t, FallReason::kHipTooLow, "hip height " + Fmt(hip_height) + " m");
    }
    if (std::abs(s.q[kTorso]) > f.max_torso_angle) {
      return Fall(t, FallReason::kTorsoBeyondLimit, "torso angle " + Fmt(s.q[kTorso]) + " rad");
    }
    if (time_in_step >= config_.guard_min_step_time && PhaseRate(s.qd) <= f.phase_rate_min) {
      return Fall(t, FallReason::kPhaseNotIncreasing,
                  "theta rate " + Fmt(PhaseRate(s.qd)) + " rad/s");
    }
    if (time_in_step > f.max_step_time_factor * f.nominal_step_time) {
      return Fall(t, FallReason::kStepTooLong, "step time " + Fmt(time_in_step) + " s");
    }
    current_.max_abs_torque = std::max(current_.max_abs_torque, u.cwiseAbs().maxCoeff());
    if (f.check_stance_contact) {
      const Vec2& grf = support.ground_reaction;
      current_.min_normal_force = std::min(current_.min_normal_force, grf.y());
      if (grf.y() <= 0.0) {
        return Fall(t, FallReason::kInadmissibleContact,
                    "stance foot unloads (normal force " + Fmt(grf.y()) + " N)");
      }
      if (std::abs(grf.x()) >
          f.friction_utilisation * model_.params().friction_coefficient * grf.y()) {
        return Fall(t, FallReason::kInadmissibleContact,
                    "stance foot slips (|Ft|/Fn = " + Fmt(std::abs(grf.x()) / grf.y()) + ")");
      }
    }
    return std::nullopt;
  }

  // A fall at time t inside the current integrator step (state from the dense output).
  SimulationResult Fall(double t, FallReason reason, std::string detail) {
    OdeState x;
    dense_.calc_state(t, x);
    return FallAt(t, Unpack(x, pis_), reason, std::move(detail));
  }

  SimulationResult FallAt(double t, const BipedState& x, FallReason reason, std::string detail) {
    if (toe_contact_) result_.obstacle.contact_time += t - contact_start_;
    current_.end_time = t;
    result_.steps.push_back(current_);
    result_.fall_reason = reason;
    result_.fall_detail = std::move(detail);
    result_.events.push_back(
        {t, EventKind::kFall, std::string(ToString(reason)) + ": " + result_.fall_detail});
    FinishAt(t, x, SimulationResult::Status::kFell);
    return std::move(result_);
  }

  void FinishAt(double t, const BipedState& x, SimulationResult::Status status) {
    result_.status = status;
    result_.final_time = t;
    result_.final_state = x;
    result_.final_stance_foot_x = stance_foot_x_;
  }

  void RecordSample(double t, const BipedState& s) {
    if (config_.sample_interval <= 0.0) return;
    Sample sample;
    sample.t = t;
    sample.step_index = context_.step_index;
    sample.x = s;
    sample.u = controller_->Compute(t, s, context_);
    sample.stance_foot_x = stance_foot_x_;
    if (toe_contact_) Accelerations(model_, s, sample.u, true, &sample.toe_force_x);
    result_.samples.push_back(sample);
  }

  // Samples on the grid t0 + k·interval up to t_end, from the dense output of the current
  // integrator step (the grid is computed from k, so it does not drift).
  void RecordSamplesUpTo(double t_end, bool inclusive) {
    if (config_.sample_interval <= 0.0) return;
    const double slack = 1e-12 * std::max(1.0, std::abs(t_end));
    while (true) {
      const double ts = t0_ + static_cast<double>(next_sample_index_) * config_.sample_interval;
      if (!(ts < t_end - slack || (inclusive && ts <= t_end + slack))) break;
      OdeState x;
      dense_.calc_state(std::min(ts, dense_.current_time()), x);
      RecordSample(ts, Unpack(x, pis_));
      ++next_sample_index_;
    }
  }

  // ---- the trip obstacle (toe_obstacle.h) ----
  enum class ObstacleEventKind { kLeaves, kOverTop, kMeets, kPassesAbove };
  struct ObstacleEvent {
    double t = 0;
    ObstacleEventKind kind = ObstacleEventKind::kLeaves;
  };

  void PlaceObstacle() {
    if (face_) return;
    face_ = controller_->Obstacle();
    if (!face_ || result_.obstacle.placed) return;
    result_.obstacle.placed = true;
    result_.obstacle.step_index = context_.step_index;
    result_.obstacle.face = *face_;
  }

  Vec2 ToeAt(const BipedState& s) const { return model_.Position(Point::kSwingFoot, s.q, pis_); }
  bool ToeAtFace(const BipedState& s) const {
    const Vec2 toe = ToeAt(s);
    if (!face_) return false;  // no obstacle in this step: nothing to be at
    return toe.x() >= face_->x - 1e-9 && toe.y() < face_->top;
  }
  BipedState StateAt(double t) {
    OdeState x;
    dense_.calc_state(t, x);
    return Unpack(x, pis_);
  }
  double ToeForceAt(double t) {
    const BipedState s = StateAt(t);
    double force = 0.0;
    Accelerations(model_, s, controller_->Compute(t, s, context_), true, &force);
    return force;
  }

  // The first time in (t_lo, t_hi] at which f rises through 0 (f(t_lo) < 0 ≤ f(t_hi)), if any.
  template <typename F>
  std::optional<double> RiseTime(F f, double t_lo, double t_hi) {
    const double f_lo = f(t_lo), f_hi = f(t_hi);
    if (!(f_lo < 0.0 && f_hi >= 0.0)) return std::nullopt;
    if (f_hi == 0.0) return t_hi;
    std::uintmax_t max_iter = 100;
    const auto bracket = boost::math::tools::toms748_solve(
        f, t_lo, t_hi, f_lo, f_hi, boost::math::tools::eps_tolerance<double>(50), max_iter);
    return bracket.second;
  }

  // The toe leaving the face (the face would have to pull, or the toe rises over the top)
  // or, while free, reaching the face's plane, inside [t_lo, t_hi]. A sign change within one
  // accepted step is bracketed by its ends (max_dt bounds the step).
  std::optional<ObstacleEvent> NextObstacleEvent(double t_lo, double t_hi) {
    if (!face_ || result_.obstacle.cleared) return std::nullopt;
    const double top = face_->top, face_x = face_->x;
    if (toe_contact_) {
      std::optional<ObstacleEvent> first;
      if (auto leaves = RiseTime([this](double t) { return ToeForceAt(t); }, t_lo, t_hi)) {
        first = ObstacleEvent{*leaves, ObstacleEventKind::kLeaves};
      }
      if (auto over = RiseTime([&](double t) { return ToeAt(StateAt(t)).y() - top; }, t_lo, t_hi);
          over && (!first || *over < first->t)) {
        first = ObstacleEvent{*over, ObstacleEventKind::kOverTop};
      }
      return first;
    }
    if (auto reaches =
            RiseTime([&](double t) { return ToeAt(StateAt(t)).x() - face_x; }, t_lo, t_hi)) {
      const bool below = ToeAt(StateAt(*reaches)).y() < top;
      return ObstacleEvent{*reaches,
                           below ? ObstacleEventKind::kMeets : ObstacleEventKind::kPassesAbove};
    }
    return std::nullopt;
  }

  void MarkCleared(double t) {
    if (result_.obstacle.cleared) return;
    result_.obstacle.cleared = true;
    result_.obstacle.cleared_time = t;
  }

  void LeaveFace(double t, bool over_top) {
    toe_contact_ = false;
    result_.obstacle.contact_time += t - contact_start_;
    result_.obstacle.release_time = t;
    if (over_top) MarkCleared(t);
    result_.events.push_back(
        {t, EventKind::kObstacleRelease,
         over_top ? "toe over the top edge" : "toe pulled back from the face"});
  }

  std::optional<SimulationResult> ApplyObstacleEvent(double t, BipedState* state) {
    switch (obstacle_event_.kind) {
      case ObstacleEventKind::kLeaves: LeaveFace(t, false); return std::nullopt;
      case ObstacleEventKind::kOverTop: LeaveFace(t, true); return std::nullopt;
      case ObstacleEventKind::kPassesAbove: MarkCleared(t); return std::nullopt;
      case ObstacleEventKind::kMeets: return ToeImpact(t, state);
    }
    return std::nullopt;
  }

  // The plastic impact of the toe on the face; *state becomes the post-impact state.
  std::optional<SimulationResult> ToeImpact(double t, BipedState* state) {
    const ToeImpactResult impact = ApplyToeImpact(model_, *state);
    if (impact.impulse_x == 0.0) return std::nullopt;  // moving away: no contact to make
    ObstacleRecord& record = result_.obstacle;
    if (record.impacts++ == 0) {
      record.first_impact_time = t;
      record.impulse_x = impact.impulse_x;
      record.stance_impulse = impact.stance_impulse;
    }
    result_.events.push_back({t, EventKind::kObstacleImpact,
                              "impact " + std::to_string(record.impacts) + ", impulse " +
                                  Fmt(impact.impulse_x) + " N s"});
    if (config_.fall.check_impact_admissibility && !impact.admissible()) {
      return FallAt(
          t, *state, FallReason::kInadmissibleContact,
          "toe impact on the obstacle: stance impulse (" + Fmt(impact.stance_impulse.x()) + ", " +
              Fmt(impact.stance_impulse.y()) + ") N s " +
              (impact.stance_not_pulled ? "outside the friction cone" : "pulls the foot"));
    }
    *state = impact.post;
    toe_contact_ = true;
    contact_start_ = t;
    return std::nullopt;
  }

  void LogContact(const BipedState& s, double toe_force, const Vec2& stance_reaction) {
    ObstacleRecord& r = result_.obstacle;
    if (face_) r.max_drift = std::max(r.max_drift, std::abs(ToeAt(s).x() - face_->x));
    r.max_force_x = std::max(r.max_force_x, toe_force);
    r.min_force_x = std::min(r.min_force_x, toe_force);
    r.min_stance_normal = std::min(r.min_stance_normal, stance_reaction.y());
    r.max_stance_normal = std::max(r.max_stance_normal, stance_reaction.y());
    if (stance_reaction.y() > 0.0) {
      r.max_friction_ratio =
          std::max(r.max_friction_ratio, std::abs(stance_reaction.x()) / stance_reaction.y());
    }
  }

  const BipedModel& model_;
  Controller* controller_;
  const SimulatorConfig& config_;
  std::optional<ObstacleFace> face_;  // the obstacle in the current step, if any
  bool toe_contact_ = false;          // the swing toe is held against it
  double contact_start_ = 0.0;
  ObstacleEvent obstacle_event_;  // the pending one
  DenseStepper dense_;
  SimulationResult result_;
  StepRecord current_;
  ControlContext context_;
  bool pis_ = true;
  double h_old_ = 0.0;
  double theta_old_ = 0.0;  // θ at the last accepted state (for switch crossings)
  LastEvaluation last_evaluation_;
  BipedState last_good_;  // last accepted state that passed every check
  double last_good_time_ = 0.0;
  double stance_foot_x_ = 0.0;
  double t0_ = 0.0;
  long next_sample_index_ = 0;
};

}  // namespace

const char* ToString(FallReason reason) {
  switch (reason) {
    case FallReason::kNone: return "none";
    case FallReason::kHipTooLow: return "hip_too_low";
    case FallReason::kTorsoBeyondLimit: return "torso_beyond_limit";
    case FallReason::kPhaseNotIncreasing: return "phase_not_increasing";
    case FallReason::kSwingFootScuff: return "swing_foot_scuff";
    case FallReason::kInadmissibleContact: return "inadmissible_contact";
    case FallReason::kStepTooLong: return "step_too_long";
    case FallReason::kLandedBehindObstacle: return "landed_behind_obstacle";
    case FallReason::kIntegratorFailure: return "integrator_failure";
  }
  return "unknown";
}

const char* ToString(SimulationResult::Status status) {
  switch (status) {
    case SimulationResult::Status::kCompletedSteps: return "completed_steps";
    case SimulationResult::Status::kTimeLimit: return "time_limit";
    case SimulationResult::Status::kFell: return "fell";
  }
  return "unknown";
}

void SimulatorConfig::Validate() const {
  TRIPRTD_THROW_UNLESS(max_steps >= 1, "SimulatorConfig.max_steps must be >= 1, got " << max_steps);
  TRIPRTD_THROW_UNLESS(max_time > 0, "SimulatorConfig.max_time must be > 0, got " << max_time);
  TRIPRTD_THROW_UNLESS(
      rel_tol > 0 && abs_tol > 0,
      "SimulatorConfig.rel_tol/abs_tol must be > 0, got " << rel_tol << ", " << abs_tol);
  TRIPRTD_THROW_UNLESS(
      initial_dt > 0 && max_dt > 0,
      "SimulatorConfig: initial_dt and max_dt must be > 0, got " << initial_dt << ", " << max_dt);
  TRIPRTD_THROW_UNLESS(
      guard_tolerance > 0 && guard_tolerance <= 1e-9,
      "SimulatorConfig.guard_tolerance must be in (0, 1e-9] m, got " << guard_tolerance);
  TRIPRTD_THROW_UNLESS(
      guard_min_step_time >= 0,
      "SimulatorConfig.guard_min_step_time must be >= 0, got " << guard_min_step_time);
  TRIPRTD_THROW_UNLESS(sample_interval >= 0,
                       "SimulatorConfig.sample_interval must be >= 0, got " << sample_interval);
  TRIPRTD_THROW_UNLESS(fall.friction_utilisation > 0 && fall.friction_utilisation <= 1,
                       "SimulatorConfig.fall.friction_utilisation must be in (0, 1], got "
                           << fall.friction_utilisation);
  TRIPRTD_THROW_UNLESS(
      fall.nominal_step_time > 0 && fall.max_step_time_factor > 0,
      "SimulatorConfig.fall: nominal_step_time and max_step_time_factor must be > 0");
}

SimulationResult Simulate(const BipedModel& model, const BipedState& x0, Controller* controller,
                          const SimulatorConfig& config, double t0) {
  TRIPRTD_THROW_UNLESS(controller != nullptr, "Simulate: controller is null");
  config.Validate();
  ThrowUnlessFinite(x0.q, "Simulate: initial state q", kCoordinateNames.data());
  ThrowUnlessFinite(x0.qd, "Simulate: initial state qd", kCoordinateNames.data());
  TRIPRTD_THROW_UNLESS(std::isfinite(t0), "Simulate: t0 is not finite");
  Run run(model, controller, config);
  return run.Execute(x0, t0);
}

BipedState IntegrateSingleSupport(const BipedModel& model, const BipedState& x0,
                                  Controller* controller, double t0, double tf, double rel_tol,
                                  double abs_tol) {
  TRIPRTD_THROW_UNLESS(controller != nullptr, "IntegrateSingleSupport: controller is null");
  TRIPRTD_THROW_UNLESS(tf >= t0, "IntegrateSingleSupport: tf " << tf << " < t0 " << t0);
  ThrowUnlessFinite(x0.q, "IntegrateSingleSupport: initial state q", kCoordinateNames.data());
  ThrowUnlessFinite(x0.qd, "IntegrateSingleSupport: initial state qd", kCoordinateNames.data());
  long evaluations = 0;
  ControlContext context;
  context.step_start_time = t0;
  const SingleSupportField field{&model, controller, &context, x0.prosthesis_in_stance,
                                 &evaluations};
  OdeState x = Pack(x0);
  odeint::integrate_adaptive(odeint::make_controlled(abs_tol, rel_tol, Stepper()), field, x, t0, tf,
                             1e-3);
  if (!AllFinite(x)) throw std::runtime_error("IntegrateSingleSupport: state became non-finite");
  return Unpack(x, x0.prosthesis_in_stance);
}

}  // namespace triprtd::biped
