#include "knee_tracker_service.h"

#include <spdlog/spdlog.h>

#include "readiness.h"

namespace triprtd::services {

Result<std::unique_ptr<KneeTrackerService>> KneeTrackerService::Create(
    const Bundle& bundle, const transport::Participant& p, transport::HealthPublisher* health,
    Settings settings) {
  auto commands = transport::Reader<KneeCommand>::Create(p);
  if (!commands) return std::unexpected(commands.error());
  auto states = transport::Reader<SensorState>::Create(p);
  if (!states) return std::unexpected(states.error());
  auto torques = transport::Writer<KneeTorque>::Create(p);
  if (!torques) return std::unexpected(torques.error());
  return std::unique_ptr<KneeTrackerService>(new KneeTrackerService(
      bundle, std::move(*commands), std::move(*states), std::move(*torques), health, settings));
}

KneeTrackerService::KneeTrackerService(const Bundle& bundle,
                                       transport::Reader<KneeCommand> commands,
                                       transport::Reader<SensorState> states,
                                       transport::Writer<KneeTorque> torques,
                                       transport::HealthPublisher* health, Settings settings)
    : core_(knee_wire::StepsOf(bundle), settings.envelope),
      commands_(std::move(commands)),
      states_(std::move(states)),
      torques_(std::move(torques)),
      health_(health),
      settings_(settings) {}

void KneeTrackerService::TakeCommands() {
  for (const KneeCommand& c : commands_.Take()) {
    if (Result<void> ok = core_.Accept(knee_wire::FromWire(c)); !ok) {
      spdlog::warn("knee_tracker: {}", ok.error().message);
      if (health_) health_->ReportError(ok.error().message);
    } else {
      spdlog::debug("knee_tracker: request {} trial {} mode {} k_p* {}", c.request_id(),
                    c.trial_id(), static_cast<int>(c.mode()), c.kp_star());
    }
  }
}

bool KneeTrackerService::Poll(std::chrono::nanoseconds timeout) {
  TakeCommands();
  if (!states_.WaitFor(timeout)) return false;
  for (const SensorState& s : states_.Take()) {
    // Wait once per request: after a wait in vain the rest of its ticks go on nominal at once
    // (a command that still comes is applied from then on). Waiting again on every tick held
    // a lockstep trial for 200 ms a tick — a minute for a command this reader never got.
    if (s.request_id() != 0 && !core_.Knows(s.request_id()) && s.request_id() != waited_in_vain_) {
      const auto until = std::chrono::steady_clock::now() + settings_.command_wait;
      while (!core_.Knows(s.request_id()) && std::chrono::steady_clock::now() < until) {
        commands_.WaitFor(std::chrono::milliseconds(5));
        TakeCommands();
      }
      if (!core_.Knows(s.request_id())) {
        waited_in_vain_ = s.request_id();
        const std::string m = "no KneeCommand for request " + std::to_string(s.request_id()) +
                              " (trial " + std::to_string(s.trial_id()) + ") within " +
                              std::to_string(settings_.command_wait.count()) +
                              " ms: nominal knee until one comes";
        spdlog::warn("knee_tracker: {}", m);
        if (health_) health_->ReportError(m);
      }
    }
    const online::KneeTorqueData t = core_.Torque(knee_wire::FromWire(s));
    const KneeTorque torque = knee_wire::ToWire(t);
    // Clamped to the torque limit: once per trial on Health (every tick would flood it at 1 kHz).
    if (torque.saturated() && (!saturation_reported_ || torque.trial_id() != saturated_trial_)) {
      saturation_reported_ = true;
      saturated_trial_ = torque.trial_id();
      const std::string m = "torque clamped to the envelope's limit at tick " +
                            std::to_string(s.tick()) + " (trial " + std::to_string(s.trial_id()) +
                            ", request " + std::to_string(s.request_id()) + ")";
      spdlog::warn("knee_tracker: {}", m);
      if (health_) health_->ReportError(m);
    }
    if (t.source == online::TorqueSource::kBadState && health_) {
      health_->ReportError("SensorState tick " + std::to_string(s.tick()) +
                           " has non-finite fields: passive knee");
    }
    if (Result<void> ok = torques_.Write(torque); !ok) {
      spdlog::error("knee_tracker: {}", ok.error().message);
      if (health_) health_->ReportError(ok.error().message);
    }
  }
  return true;
}

void KneeTrackerService::Run(transport::StopSignal& stop) {
  InputGate gate("knee_tracker",
                 {{"KneeCommand", [this] { return commands_.matched(); }},
                  {"SensorState", [this] { return states_.matched(); }}},
                 kInputWait);
  while (!stop.stop_requested()) {
    if (gate.Opens()) AnnounceReady(health_, "serving");
    Poll(std::chrono::milliseconds(50));
  }
  const online::KneeTrackerCore::Stats& s = core_.stats();
  spdlog::info(
      "knee_tracker: {} commands ({} rejected), {} ticks: {} recovery, {} nominal, {} stale, {} "
      "unknown "
      "request, {} bad states, {} saturated",
      s.commands, s.rejected, s.ticks, s.recovery_ticks, s.nominal_ticks, s.stale_ticks,
      s.unknown_request_ticks, s.bad_states, s.saturated);
}

}  // namespace triprtd::services
