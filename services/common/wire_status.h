#pragma once
/// planner::PlanStatus ↔ the IDL's PlanStatus (idl/common.idl lists them in the same order).
/// One place for the mapping every service that reads or writes PlanResult needs.

#include "triprtd/idl/common.h"
#include "triprtd/planner/planner.h"

namespace triprtd::services {

inline PlanStatus PlanStatusToWire(planner::PlanStatus status) {
  switch (status) {
    case planner::PlanStatus::kFeasible: return PLAN_FEASIBLE;
    case planner::PlanStatus::kEmptyConstraintSet: return PLAN_EMPTY_CONSTRAINT_SET;
    case planner::PlanStatus::kInfeasible: return PLAN_INFEASIBLE;
    case planner::PlanStatus::kDeadline: return PLAN_DEADLINE;
    case planner::PlanStatus::kBadInput: return PLAN_BAD_INPUT;
  }
  return PLAN_BAD_INPUT;
}

/// An enumerator outside the IDL's (a malformed sample) keeps its value, so the reader's
/// validation can refuse it by number.
inline planner::PlanStatus PlanStatusFromWire(PlanStatus status) {
  switch (status) {
    case PLAN_FEASIBLE: return planner::PlanStatus::kFeasible;
    case PLAN_EMPTY_CONSTRAINT_SET: return planner::PlanStatus::kEmptyConstraintSet;
    case PLAN_INFEASIBLE: return planner::PlanStatus::kInfeasible;
    case PLAN_DEADLINE: return planner::PlanStatus::kDeadline;
    case PLAN_BAD_INPUT: return planner::PlanStatus::kBadInput;
  }
  return static_cast<planner::PlanStatus>(static_cast<int>(status));
}

}  // namespace triprtd::services
