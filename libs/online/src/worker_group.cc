#include "triprtd/online/worker_group.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "triprtd/common/check.h"
#include "triprtd/reach/heel_strike_set.h"

namespace triprtd::online {

Result<KpOwnership> KpOwnership::Explicit(std::vector<int> indices, int subintervals,
                                          const std::string& flag) {
  if (subintervals < 1) {
    return Fail("--subintervals: must be >= 1, got " + std::to_string(subintervals));
  }
  if (indices.empty()) return Fail(flag + ": names no K_p subinterval");
  std::sort(indices.begin(), indices.end());
  for (std::size_t j = 0; j < indices.size(); ++j) {
    if (indices[j] < 0 || indices[j] >= subintervals) {
      return Fail(flag + ": " + std::to_string(indices[j]) + " is not in [0, " +
                  std::to_string(subintervals) + ") (--subintervals)");
    }
    if (j > 0 && indices[j] == indices[j - 1]) {
      return Fail(flag + ": " + std::to_string(indices[j]) + " is named twice");
    }
  }
  return KpOwnership{subintervals, std::move(indices)};
}

Result<KpOwnership> KpOwnership::Interleaved(int process, int processes, int subintervals) {
  if (processes < 1 || processes > subintervals) {
    return Fail("--processes: " + std::to_string(processes) + " is not in [1, " +
                std::to_string(subintervals) + "] (--subintervals)");
  }
  if (process < 0 || process >= processes) {
    return Fail("--process: " + std::to_string(process) + " is not in [0, " +
                std::to_string(processes) + ") (--processes)");
  }
  std::vector<int> indices;
  for (int k = process; k < subintervals; k += processes) indices.push_back(k);
  return Explicit(std::move(indices), subintervals);
}

std::string KpOwnership::Describe() const {
  std::ostringstream s;
  s << "K_p ";
  for (std::size_t j = 0; j < indices.size(); ++j) s << (j > 0 ? ", " : "") << indices[j];
  s << " of " << subintervals;
  return s.str();
}

WorkerGroup::WorkerGroup(const PlanningContext& context, const KpOwnership& ownership)
    : ownership_(ownership) {
  const Result<KpOwnership> checked =
      KpOwnership::Explicit(ownership.indices, ownership.subintervals);
  if (!checked) throw ContractViolation("WorkerGroup: " + checked.error().message);
  cores_.reserve(ownership.indices.size());
  for (const int k : ownership.indices) {
    cores_.emplace_back(context, k, reach::UniformSubinterval(k, ownership.subintervals));
  }
}

int WorkerGroup::Plan(const PlanRequestData& request, Clock::time_point deadline_at,
                      const std::function<void(PlanResultData&&)>& emit,
                      const std::function<Clock::time_point()>& now) const {
  int unplanned = 0;
  // A deadline_s the cores would refuse is theirs to name (kBadInput), not a deadline passed.
  const bool timed = std::isfinite(request.deadline_s) && request.deadline_s > 0.0;
  for (const WorkerCore& core : cores_) {
    const Clock::time_point start = now();
    if (timed && start >= deadline_at) {
      PlanResultData late;
      late.request_id = request.request_id;
      late.worker_id = core.worker_id();
      late.kp_lo = core.kp().lo;
      late.kp_hi = core.kp().hi;
      late.status = planner::PlanStatus::kDeadline;
      late.detail = "not planned: the round's deadline had passed when this K_p's turn came";
      ++unplanned;
      emit(std::move(late));
      continue;
    }
    PlanRequestData budgeted = request;
    if (timed && request.solver == PlanRequestData::kIpopt) {
      const double left_s = std::chrono::duration<double>(deadline_at - start).count();
      budgeted.deadline_s = std::min(request.deadline_s, left_s);
    }
    emit(core.Handle(budgeted, deadline_at));
  }
  return unplanned;
}

}  // namespace triprtd::online
