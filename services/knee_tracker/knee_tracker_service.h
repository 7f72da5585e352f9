#pragma once
/// The knee_tracker service: KneeCommand and SensorState in, KneeTorque out, one torque per
/// tick (lockstep with the simulator). The first tick whose request id has no command yet waits
/// up to `command_wait` for it (the arbiter's command and the simulator's first tick travel on
/// different writers, so DDS does not order them); if none comes, that request's ticks go on
/// with the nominal knee without waiting again, and a command that comes later applies.

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>

#include "knee_wire.h"
#include "triprtd/transport/endpoint.h"

namespace triprtd::services {

class KneeTrackerService {
 public:
  struct Settings {
    std::chrono::milliseconds command_wait{200};
    std::optional<tracking::KneeEnvelope>
        envelope;  ///< the actuator's limits; default: the bundle's
  };
  static Result<std::unique_ptr<KneeTrackerService>> Create(const Bundle& bundle,
                                                            const transport::Participant& p,
                                                            transport::HealthPublisher* health,
                                                            Settings settings);
  /// Serves until `stop` is requested.
  void Run(transport::StopSignal& stop);
  /// Handles what has arrived, waiting up to `timeout` for a SensorState; false if none came.
  bool Poll(std::chrono::nanoseconds timeout);
  const online::KneeTrackerCore& core() const { return core_; }

 private:
  KneeTrackerService(const Bundle& bundle, transport::Reader<KneeCommand> commands,
                     transport::Reader<SensorState> states, transport::Writer<KneeTorque> torques,
                     transport::HealthPublisher* health, Settings settings);
  void TakeCommands();

  online::KneeTrackerCore core_;
  transport::Reader<KneeCommand> commands_;
  transport::Reader<SensorState> states_;
  transport::Writer<KneeTorque> torques_;
  transport::HealthPublisher* health_;
  Settings settings_;
  std::uint32_t saturated_trial_ = 0;  // the last trial whose clamping went to Health
  bool saturation_reported_ = false;
  std::uint64_t waited_in_vain_ = 0;  // the last request whose command did not come in command_wait
};

}  // namespace triprtd::services
