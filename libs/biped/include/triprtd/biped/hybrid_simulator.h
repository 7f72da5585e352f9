#pragma once
/// Hybrid simulation of walking: single-support dynamics under a controller, heel strike
/// located by root finding on the integrator's dense output, impact map, relabel, repeat.
///
/// Integration uses Boost.Odeint's dense-output Dormand–Prince 5(4) with adaptive error
/// control; the guard (swing-foot height) is bracketed between accepted steps and solved
/// with TOMS 748 on the continuous extension, never by the step size.

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "triprtd/biped/impact.h"
#include "triprtd/biped/model.h"
#include "triprtd/biped/toe_obstacle.h"

namespace triprtd::biped {

/// What a controller knows about the step in progress.
struct ControlContext {
  int step_index = 0;          ///< 0 for the first step
  double step_start_time = 0;  ///< [s]
};

/// Joint-torque controller. Compute() is called inside the integrator (several times per
/// step, at trial stages), so it must depend only on its arguments and on state changed in
/// OnStepStart().
class Controller {
 public:
  virtual ~Controller() = default;
  virtual Torques Compute(double t, const BipedState& x, const ControlContext& context) = 0;
  /// Whether heel strike may end the step now (a toe catch masks it). Default: always.
  virtual bool GuardEnabled(double /*t*/, const BipedState& /*x*/,
                            const ControlContext& /*context*/) {
    return true;
  }
  /// Called once when a step starts (at t0 and after every impact).
  virtual void OnStepStart(double /*t*/, const BipedState& /*x*/,
                           const ControlContext& /*context*/) {}
  /// A phase θ at which the controller changes mode within the step (a toe catch begins or
  /// ends), or NaN for none. The simulator locates the crossing θ(t) = value on the dense
  /// output, calls OnPhaseSwitch there and restarts the integrator from that state, so a
  /// discontinuous control law never lies inside one integrator step. Queried after every
  /// step start and every switch.
  virtual double NextSwitchPhase() const { return std::numeric_limits<double>::quiet_NaN(); }
  virtual void OnPhaseSwitch(double /*t*/, const BipedState& /*x*/,
                             const ControlContext& /*context*/) {}
  /// Sampled-data control: a time at which the controller samples the state (a control tick),
  /// or NaN for none. The simulator integrates exactly to it, calls OnTimeSwitch with the
  /// state there and restarts the integrator, so a zero-order-held input never changes inside
  /// an integrator step. Must be later than the previous tick (earlier ones are ignored).
  /// Queried after every accepted step, step start and switch. Ticks are not logged as events.
  virtual double NextSwitchTime() const { return std::numeric_limits<double>::quiet_NaN(); }
  virtual void OnTimeSwitch(double /*t*/, const BipedState& /*x*/,
                            const ControlContext& /*context*/) {}
  /// The trip obstacle the scenario has put in front of the swing toe in the current step, or
  /// nullopt. Queried after every step start and switch; the simulator owns its physics (the
  /// toe's impact on the face, the one-sided contact, release and clearance, toe_obstacle.h)
  /// and removes it at the step's heel strike.
  virtual std::optional<ObstacleFace> Obstacle() const { return std::nullopt; }
};

/// Why a simulation ended in a fall.
enum class FallReason {
  kNone,
  kHipTooLow,             ///< hip height below the threshold
  kTorsoBeyondLimit,      ///< |q_h1| beyond the limit
  kPhaseNotIncreasing,    ///< θ̇ ≤ 0 mid-step
  kSwingFootScuff,        ///< swing foot below ground while the guard is masked, or behind
                          ///< the stance foot at contact
  kInadmissibleContact,   ///< impact or stance-foot contact violates unilateral/friction limits
  kStepTooLong,           ///< step time beyond the limit (3× nominal by default)
  kLandedBehindObstacle,  ///< heel strike with the swing toe still behind the obstacle
  kIntegratorFailure,     ///< non-finite state or step size collapse
};
const char* ToString(FallReason reason);

/// Limits that define a fall.
struct FallCriteria {
  double min_hip_height = 0.45;       ///< [m]
  double max_torso_angle = 1.2;       ///< |q_h1| limit [rad]
  double phase_rate_min = 0.0;        ///< fall if θ̇ ≤ this after guard_min_step_time [rad/s]
  double scuff_depth = 1e-4;          ///< swing-foot penetration counted as a scuff [m]
  double nominal_step_time = 1.0;     ///< [s]
  double max_step_time_factor = 3.0;  ///< step time limit = factor × nominal
  bool check_stance_contact = true;   ///< single-support GRF unilateral and in the friction cone
  /// Fraction of μ the stance foot may use before it counts as slipping, (0, 1]: < 1 asks for
  /// a friction margin (a recovery that slips at 0.99 μ is not a robust recovery).
  double friction_utilisation = 1.0;
  /// Heel-strike and toe-obstacle impulses must be admissible (normal impulse positive,
  /// inside the friction cone, old stance foot lifting off). Off only for the "paper physics"
  /// comparison, together with check_stance_contact (a bilaterally held stance foot).
  bool check_impact_admissibility = true;
};

struct SimulatorConfig {
  int max_steps = 10;      ///< stop after this many impacts
  double max_time = 20.0;  ///< [s]
  /// Integrator tolerances. At 1e-7 the heel-strike state of a controlled step differs from a
  /// 1e-13 reference by ~4e-8 (tested), far below the 1e-4 gait checks, at ~70 % of the cost
  /// of 1e-8; stages that differentiate the step map numerically should tighten them.
  double rel_tol = 1e-7;              ///< integrator relative tolerance
  double abs_tol = 1e-7;              ///< integrator absolute tolerance
  double initial_dt = 1e-3;           ///< [s]
  double max_dt = 1e-2;               ///< bounds the guard bracket width [s]
  double min_dt = 1e-12;              ///< smaller steps mean the integrator failed [s]
  double guard_tolerance = 1e-10;     ///< |swing-foot height| at the located event [m]
  double guard_min_step_time = 0.05;  ///< guard masked this long after each impact [s]
  double sample_interval = 0.0;       ///< > 0: record samples at this interval [s]
  FallCriteria fall;

  /// Throws ContractViolation naming the bad field.
  void Validate() const;
};

enum class EventKind {
  kHeelStrike,
  kFall,
  kTimeLimit,
  kStepLimit,
  kPhaseSwitch,
  kObstacleImpact,   ///< the swing toe hits the obstacle's face
  kObstacleRelease,  ///< it leaves the face (pulled back, or over the top edge)
};

struct Event {
  double time = 0;
  EventKind kind = EventKind::kHeelStrike;
  std::string detail;
};

/// One completed (or aborted) step.
struct StepRecord {
  int index = 0;
  bool prosthesis_in_stance = true;
  double start_time = 0;  ///< [s]
  double end_time = 0;    ///< heel strike (or abort) time [s]
  double duration() const { return end_time - start_time; }
  BipedState start_state;       ///< post-impact state that began the step
  BipedState pre_impact;        ///< state at heel strike
  BipedState post_impact;       ///< relabelled post-impact state
  double guard_residual = 0;    ///< swing-foot height at the located event [m]
  double step_length = 0;       ///< swing-foot x relative to the stance foot at impact [m]
  Vec2 impulse = Vec2::Zero();  ///< impact impulse on the new stance foot [N·s]
  bool impact_admissible = false;
  double min_normal_force = 0;  ///< smallest stance GRF normal seen at accepted steps [N]
  double max_abs_torque = 0;    ///< [N·m]
};

/// A dense-output sample of the trajectory.
struct Sample {
  double t = 0;
  int step_index = 0;
  BipedState x;
  Torques u = Torques::Zero();
  double stance_foot_x = 0;  ///< world x of the stance foot [m]
  double toe_force_x = 0;    ///< the obstacle's horizontal force on the swing toe [N] (0: none)
};

/// What the trip obstacle did in the step it stood in (SimulationResult::obstacle).
struct ObstacleRecord {
  bool placed = false;
  int step_index = 0;
  ObstacleFace face;
  int impacts = 0;                     ///< the catch, plus one per second catch below the top
  double first_impact_time = 0;        ///< [s]
  double impulse_x = 0;                ///< Λ of the first impact [N·s], ≤ 0
  Vec2 stance_impulse = Vec2::Zero();  ///< the stance foot's share of it (t, n) [N·s]
  double contact_time = 0;             ///< time the toe spent against the face [s]
  /// Over the accepted integrator points in contact:
  double max_drift = 0;                                           ///< max |x_toe − face.x| [m]
  double max_force_x = -std::numeric_limits<double>::infinity();  ///< largest λx [N] (≤ 0)
  double min_force_x = std::numeric_limits<double>::infinity();   ///< strongest push [N]
  double min_stance_normal = std::numeric_limits<double>::infinity();   ///< [N]
  double max_stance_normal = -std::numeric_limits<double>::infinity();  ///< [N]
  double max_friction_ratio = 0;                                        ///< stance |Ft|/Fn [-]
  double release_time = std::numeric_limits<double>::quiet_NaN();       ///< last left the face [s]
  bool cleared = false;  ///< the toe passed above the top edge
  double cleared_time = std::numeric_limits<double>::quiet_NaN();  ///< when it did [s]
};

struct SimulationResult {
  enum class Status { kCompletedSteps, kTimeLimit, kFell };
  Status status = Status::kTimeLimit;
  FallReason fall_reason = FallReason::kNone;
  std::string fall_detail;
  std::vector<StepRecord> steps;  ///< completed steps (impacts), plus an aborted one on a fall
  std::vector<Event> events;
  std::vector<Sample> samples;
  ObstacleRecord obstacle;  ///< the trip obstacle, if a controller placed one
  BipedState final_state;
  double final_time = 0;
  double final_stance_foot_x = 0;
  long rhs_evaluations = 0;
  long integrator_steps = 0;
  bool fell() const { return status == Status::kFell; }
};
const char* ToString(SimulationResult::Status status);

/// Simulates from `x0` at `t0` until max_steps impacts, max_time or a fall. Throws
/// ContractViolation for a non-finite initial state (naming the coordinate) or a bad config;
/// every other outcome, including integrator failure, is reported in the result.
SimulationResult Simulate(const BipedModel& model, const BipedState& x0, Controller* controller,
                          const SimulatorConfig& config, double t0 = 0.0);

/// Integrates single support only (no guard, no fall checks) from t0 to tf; for tests and
/// for offline stages that need the continuous flow.
BipedState IntegrateSingleSupport(const BipedModel& model, const BipedState& x0,
                                  Controller* controller, double t0, double tf, double rel_tol,
                                  double abs_tol);

/// A controller that applies zero torque.
class ZeroTorqueController final : public Controller {
 public:
  Torques Compute(double, const BipedState&, const ControlContext&) override {
    return Torques::Zero();
  }
};

}  // namespace triprtd::biped
