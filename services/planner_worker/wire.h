#pragma once
/// The planner worker's codec: IDL PlanRequest / PlanResult <-> libs/online's PlanRequestData /
/// PlanResultData, at the edge. Nothing is validated here beyond what the wire types cannot
/// express: WorkerCore::Handle checks every field and names the bad one. Enumerators outside
/// the IDL's range pass through as their raw value so WorkerCore reports them ("cost_kind:
/// unknown value 7").

#include <cstddef>

#include "triprtd/idl/planning.h"
#include "triprtd/online/worker_core.h"

namespace triprtd::services::planner_worker {

/// IDL bound of PlanResult.feasible (sequence<Interval, 16>).
inline constexpr std::size_t kMaxFeasibleIntervals = 16;
/// IDL bound of PlanResult.detail (string<256>) [bytes].
inline constexpr std::size_t kMaxDetailBytes = 256;

online::PlanRequestData FromWire(const PlanRequest& request);

/// `solver` is the one the request asked for (PlanResultData does not carry it). The feasible
/// set keeps its first kMaxFeasibleIntervals intervals (a subset: still only feasible k_p);
/// `detail` is cut to kMaxDetailBytes on a UTF-8 boundary.
PlanResult ToWire(const online::PlanResultData& result, online::PlanRequestData::SolverKind solver);

// The status mapping is services/common/wire_status.h (PlanStatusToWire / PlanStatusFromWire).

}  // namespace triprtd::services::planner_worker
