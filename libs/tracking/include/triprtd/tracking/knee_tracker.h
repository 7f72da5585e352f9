#pragma once
/// The prosthetic knee's tracking controller (the paper's eq. 8) with a safety envelope: PD on
/// the θ-parameterised trajectory q̃_p(τ; k_p*) plus the gait's feedforward torque at the same
/// phase, saturated at the actuator's limit. The same object computes the torque in process
/// (the experiment, the target-set labelling) and in the knee_tracker service, so the two
/// agree to the bit.

#include "triprtd/common/result.h"
#include "triprtd/gait/gait.h"
#include "triprtd/stumble/toe_catch.h"
#include "triprtd/tracking/knee_trajectory.h"

namespace triprtd::tracking {

struct KneeGains {
  double kp = 1500;  ///< G1 [N·m/rad]
  double kd = 60;    ///< G2 [N·m·s/rad]
};

/// What the tracker will follow and apply. A commanded trajectory that leaves the angle or
/// rate limits anywhere on τ ∈ [0, 1] is refused (Admit); torque past the limit is clamped.
struct KneeEnvelope {
  /// The actuator's range. The planner's trajectories (every step length, k_h_model and k_p
  /// in [0, 1]) span −0.16 … 0.375 rad and 3.3 rad/s (measured, tests/libs/tracking): the
  /// RABBIT-based library straightens the stance knee past 0 during recoveries, more than a
  /// human knee would. At q_max = 0.2 rad, 5 of 92 plans were refused.
  double q_min = -1.8;        ///< [rad] (flexion is negative)
  double q_max = 0.45;        ///< [rad] (hyperextension stop)
  double rate_max = 10.0;     ///< |q̇_p,ref| [rad/s] at the fit's own time scale
  double torque_max = 100.0;  ///< [N·m], the actuator
  /// Throws ContractViolation naming the bad field.
  void Validate() const;
};

/// The envelope check of a commanded trajectory (KneeTracker::Admit): refuses, naming the limit
/// and τ, a trajectory that leaves it on 101 points of τ at the trajectory's own time scale.
Result<void> AdmitTrajectory(const KneeEnvelope& envelope, const KneeTrajectory& trajectory);

struct KneeTorque {
  double torque = 0;       ///< [N·m]
  bool saturated = false;  ///< clamped to ±torque_max
  KneeReference reference;
};

class KneeTracker {
 public:
  /// `gait` (the step length's nominal gait, for the feedforward) must outlive this.
  KneeTracker(const gait::Gait& gait, KneeGains gains, KneeEnvelope envelope);
  /// Refuses, naming the limit and τ, a trajectory that leaves the envelope (checked on 101
  /// points of τ, at the trajectory's own time scale).
  Result<void> Admit(const KneeTrajectory& trajectory) const {
    return AdmitTrajectory(envelope_, trajectory);
  }
  KneeTorque Torque(const KneeTrajectory& trajectory, const biped::BipedState& x) const;
  const KneeEnvelope& envelope() const { return envelope_; }

 private:
  const gait::Gait& gait_;
  KneeGains gains_;
  KneeEnvelope envelope_;
};

/// How trials track the planned knee: sampled at `tick` (an embedded 1 kHz loop, and what the
/// DDS deployment does), or continuously (tick = 0; the law evaluated inside the integrator).
struct KneeTrackingSettings {
  double tick = 1e-3;  ///< [s], >= 0
  KneeGains gains;
  KneeEnvelope envelope;
  static KneeTrackingSettings FromToeCatch(const stumble::ToeCatchConfig& config, double tick);
};

/// The stumble toward the human's k_h with the prosthetic knee tracking q̃_p(τ; k_p) timed by
/// k_h_model, anchored at the state of the catch (the knee's first call: KneeTrajectory::
/// AnchoredAt). `fit` and `gait` must outlive the spec. Throws ContractViolation for k outside
/// [0, 1] or a negative tick.
stumble::StumbleSpec TrackedKneeStumble(const stumble::StepLengthFit& fit, const gait::Gait& gait,
                                        double k_h, double k_h_model, double k_p,
                                        const KneeTrackingSettings& settings);

}  // namespace triprtd::tracking
