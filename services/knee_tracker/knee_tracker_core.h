#pragma once
/// The knee tracker's decisions, without DDS: which command a SensorState tick follows, and the
/// torque. KNEE_RECOVERY tracks q̃_p(τ; k_p*) with tracking::KneeTracker (the same object the
/// in-process experiment uses, so torques agree to the bit); KNEE_FALLBACK, KNEE_NOMINAL, a
/// rejected or unknown command, and ticks outside a command's validity get the nominal
/// phase-based knee. Commands outside the envelope, with non-finite or out-of-range fields, or
/// an unknown step length are rejected with a reason.

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "service_support.h"
#include "triprtd/gait/phase_controller.h"
#include "triprtd/idl/control.h"
#include "triprtd/idl/state.h"
#include "triprtd/tracking/knee_tracker.h"

namespace triprtd::services {

class KneeTrackerCore {
 public:
  /// Why a tick got the torque it got.
  enum class Source { kRecovery, kNominalCommanded, kNominalNoCommand, kNominalRejected, kNominalStale, kBadState };
  /// KneeTorque.source; the torque's applied_request_id is the request's only for kRecovery and
  /// kNominalCommanded (a command followed), else 0.
  static TorqueSource ToWire(Source source);

  struct Stats {
    std::uint64_t commands = 0, rejected = 0, ticks = 0, recovery_ticks = 0, nominal_ticks = 0;
    std::uint64_t stale_ticks = 0, unknown_request_ticks = 0, bad_states = 0, saturated = 0;
  };

  /// `bundle` must outlive this.
  /// `envelope`: the actuator's limits (every step length); default: the bundle config's.
  explicit KneeTrackerCore(const Bundle& bundle, std::optional<tracking::KneeEnvelope> envelope = std::nullopt);
  /// Stores the command under its request id (the last 256 are kept); an error says why it was
  /// rejected (the request then runs on the nominal knee).
  Result<void> Accept(const KneeCommand& command);
  bool Knows(std::uint64_t request_id) const { return commands_.count(request_id) > 0; }
  KneeTorque Torque(const SensorState& state, Source* source = nullptr);
  const Stats& stats() const { return stats_; }

 private:
  struct Stored {
    KneeCommand command;
    bool rejected = false;
    std::optional<tracking::KneeTrajectory> trajectory;
  };
  double NominalTorque(int step, const SensorState& state);

  const Bundle& bundle_;
  std::vector<tracking::KneeTracker> trackers_;     // per step length
  std::vector<gait::PhaseController> nominal_;      // per step length
  std::map<std::uint64_t, Stored> commands_;
  std::deque<std::uint64_t> order_;
  Stats stats_;
};

}  // namespace triprtd::services
