#include "wire.h"

#include <algorithm>

#include "service_support.h"
#include "wire_status.h"

namespace triprtd::services::planner_worker {

online::PlanRequestData FromWire(const PlanRequest& r) {
  online::PlanRequestData d;
  d.request_id = r.request_id();
  d.trial_id = r.trial_id();
  for (int j = 0; j < biped::kNq; ++j) d.q0[j] = r.q0_rad()[static_cast<std::size_t>(j)];
  d.step_length_index = r.step_length_index();
  d.kh_lo = r.kh_lo();
  d.kh_hi = r.kh_hi();
  switch (r.cost()) {
    case COST_ZERO: d.cost_kind = planner::Cost::Kind::kZero; break;
    case COST_PREFERRED: d.cost_kind = planner::Cost::Kind::kPreferred; break;
    case COST_KNEE_WORK: d.cost_kind = planner::Cost::Kind::kKneeWork; break;
    default: d.cost_kind = static_cast<planner::Cost::Kind>(static_cast<int>(r.cost())); break;
  }
  d.preferred_kp = r.preferred_kp();
  d.deadline_s = r.deadline_s();
  d.safety = {r.knee_limits(), r.ground_clearance(), r.obstacle_clearance()};
  switch (r.solver()) {
    case SOLVER_EXACT: d.solver = online::PlanRequestData::kExact; break;
    case SOLVER_IPOPT: d.solver = online::PlanRequestData::kIpopt; break;
    default:
      d.solver = static_cast<online::PlanRequestData::SolverKind>(static_cast<int>(r.solver()));
      break;
  }
  return d;
}

PlanResult ToWire(const online::PlanResultData& r, online::PlanRequestData::SolverKind solver) {
  PlanResult w;
  w.request_id(r.request_id);
  w.worker_id(static_cast<std::uint32_t>(r.worker_id));
  w.kp_lo(r.kp_lo);
  w.kp_hi(r.kp_hi);
  w.status(PlanStatusToWire(r.status));
  w.solver(solver == online::PlanRequestData::kIpopt ? SOLVER_IPOPT : SOLVER_EXACT);
  w.kp_star(r.kp_star);
  w.cost(r.cost);
  w.margin_m(r.margin);
  const std::size_t n = std::min(r.feasible_set.size(), kMaxFeasibleIntervals);
  w.feasible().reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    Interval interval;
    interval.lo(r.feasible_set[i].first);
    interval.hi(r.feasible_set[i].second);
    w.feasible().push_back(interval);
  }
  w.reach_us(r.reach_us);
  w.constraint_us(r.constraint_us);
  w.solve_us(r.solve_us);
  w.total_us(r.total_us);
  w.detail(TruncateUtf8(r.detail, kMaxDetailBytes));
  return w;
}

}  // namespace triprtd::services::planner_worker
