#include "knee_tracker_core.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "wire_state.h"

namespace triprtd::services {
namespace {
constexpr std::size_t kKeptCommands = 256;
}

TorqueSource KneeTrackerCore::ToWire(Source source) {
  switch (source) {
    case Source::kRecovery: return TORQUE_RECOVERY;
    case Source::kNominalCommanded: return TORQUE_NOMINAL_COMMANDED;
    case Source::kNominalNoCommand: return TORQUE_NOMINAL_NO_COMMAND;
    case Source::kNominalRejected: return TORQUE_NOMINAL_REJECTED;
    case Source::kNominalStale: return TORQUE_NOMINAL_STALE;
    case Source::kBadState: return TORQUE_PASSIVE_BAD_STATE;
  }
  return TORQUE_NOMINAL_NO_COMMAND;
}

KneeTrackerCore::KneeTrackerCore(const Bundle& bundle, std::optional<tracking::KneeEnvelope> envelope)
    : bundle_(bundle) {
  const auto& fits = bundle_.planning->fits();
  for (int s = 0; s < static_cast<int>(fits.size()); ++s) {
    const tracking::KneeTrackingSettings k = offline::KneeTrackingFor(bundle_.config, fits[s].step_length);
    trackers_.emplace_back(bundle_.GaitOf(s), k.gains, envelope.value_or(k.envelope));
    nominal_.emplace_back(bundle_.GaitOf(s), bundle_.config.toe_catch.nominal);
  }
}

Result<void> KneeTrackerCore::Accept(const KneeCommand& c) {
  ++stats_.commands;
  Stored stored;
  stored.command = c;
  std::ostringstream why;
  const int steps = static_cast<int>(trackers_.size());
  if (c.mode() != KNEE_RECOVERY && c.mode() != KNEE_NOMINAL && c.mode() != KNEE_FALLBACK) {
    why << "mode " << static_cast<int>(c.mode()) << " unknown";
  } else if (c.step_length_index() < 0 || c.step_length_index() >= steps) {
    why << "step_length_index " << c.step_length_index() << " not in [0, " << steps << ")";
  } else if (c.valid_from_tick() > c.valid_until_tick()) {
    why << "valid_from_tick " << c.valid_from_tick() << " after valid_until_tick " << c.valid_until_tick();
  } else if (c.mode() == KNEE_RECOVERY) {
    if (!std::isfinite(c.kp_star()) || c.kp_star() < 0.0 || c.kp_star() > 1.0) {
      why << "kp_star " << c.kp_star() << " not in [0, 1]";
    } else if (!std::isfinite(c.kh_model()) || c.kh_model() < 0.0 || c.kh_model() > 1.0) {
      why << "kh_model " << c.kh_model() << " not in [0, 1]";
    } else {
      stored.trajectory.emplace(bundle_.planning->fits()[c.step_length_index()], c.kh_model(), c.kp_star());
      if (Result<void> ok = trackers_[c.step_length_index()].Admit(*stored.trajectory); !ok) {
        why << "outside the safety envelope: " << ok.error().message;
        stored.trajectory.reset();
      }
    }
  }
  stored.rejected = !why.str().empty();
  stats_.rejected += stored.rejected;
  if (commands_.count(c.request_id()) == 0) {
    order_.push_back(c.request_id());
    if (order_.size() > kKeptCommands) {
      commands_.erase(order_.front());
      order_.pop_front();
    }
  }
  commands_.erase(c.request_id());  // a re-sent command replaces the old one
  commands_.emplace(c.request_id(), std::move(stored));
  if (!why.str().empty()) {
    return Fail("KneeCommand request " + std::to_string(c.request_id()) + " rejected: " + why.str());
  }
  return {};
}

double KneeTrackerCore::NominalTorque(int step, const SensorState& s) {
  const biped::BipedState x = ToBipedState(s);
  const double u = nominal_[step].Compute(s.t_s(), x, biped::ControlContext{})[3];
  const double limit = trackers_[step].envelope().torque_max;
  return std::clamp(u, -limit, limit);
}

KneeTorque KneeTrackerCore::Torque(const SensorState& s, Source* source) {
  ++stats_.ticks;
  KneeTorque out;
  out.tick(s.tick());
  out.trial_id(s.trial_id());
  Source why = Source::kNominalNoCommand;
  if (!AllFinite(s)) {
    ++stats_.bad_states;
    out.torque_nm(0.0);  // a passive knee rather than a torque computed from garbage
    out.source(TORQUE_PASSIVE_BAD_STATE);
    if (source) *source = Source::kBadState;
    return out;
  }
  const auto it = commands_.find(s.request_id());
  const Stored* stored = it == commands_.end() ? nullptr : &it->second;
  const int steps = static_cast<int>(trackers_.size());
  int step = stored && stored->command.step_length_index() >= 0 && stored->command.step_length_index() < steps
                 ? stored->command.step_length_index()
                 : -1;
  if (stored && !stored->rejected && (s.tick() < stored->command.valid_from_tick() ||
                                      s.tick() > stored->command.valid_until_tick())) {
    why = Source::kNominalStale;
    ++stats_.stale_ticks;
  } else if (stored && !stored->rejected && stored->command.mode() == KNEE_RECOVERY) {
    const tracking::KneeTorque t = trackers_[step].Torque(*stored->trajectory, ToBipedState(s));
    out.torque_nm(t.torque);
    out.saturated(t.saturated);
    out.applied_request_id(s.request_id());
    out.source(TORQUE_RECOVERY);
    stats_.saturated += t.saturated;
    ++stats_.recovery_ticks;
    if (source) *source = Source::kRecovery;
    return out;
  } else if (stored && !stored->rejected) {
    why = Source::kNominalCommanded;
  } else if (stored) {
    why = Source::kNominalRejected;
  } else {
    ++stats_.unknown_request_ticks;
  }
  // The nominal knee needs a gait: the command's; with none (or a bad index) the wire names no
  // step length, so the middle gait's.
  if (step < 0) step = steps / 2;
  out.torque_nm(NominalTorque(step, s));
  out.source(ToWire(why));
  if (why == Source::kNominalCommanded) out.applied_request_id(s.request_id());
  ++stats_.nominal_ticks;
  if (source) *source = why;
  return out;
}

}  // namespace triprtd::services
