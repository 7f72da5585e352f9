#pragma once
/// The knee tracker's edge: KneeCommand, SensorState and KneeTorque to and from
/// online::KneeTrackerCore's plain types, and the per-step knees from the bundle.

#include <vector>

#include "service_support.h"
#include "triprtd/idl/control.h"
#include "triprtd/idl/state.h"
#include "triprtd/online/knee_tracker_core.h"

namespace triprtd::services::knee_wire {

online::KneeCommandData FromWire(const KneeCommand& command);
online::KneeTick FromWire(const SensorState& state);
TorqueSource ToWire(online::TorqueSource source);
KneeTorque ToWire(const online::KneeTorqueData& torque);

/// Per step length: the bundle's gait and fit, the config's tracking (gains, envelope, tick)
/// at that step length, and the nominal controller. `bundle` must outlive the result.
std::vector<online::KneeStep> StepsOf(const Bundle& bundle);

}  // namespace triprtd::services::knee_wire
