#include "triprtd/online/worker_group.h"

#include <algorithm>
#include <cmath>
#include <exception>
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

WorkerGroup::WorkerGroup(const PlanningContext& context, const KpOwnership& ownership, int threads)
    : ownership_(ownership) {
  const Result<KpOwnership> checked =
      KpOwnership::Explicit(ownership.indices, ownership.subintervals);
  if (!checked) throw ContractViolation("WorkerGroup: " + checked.error().message);
  TRIPRTD_THROW_UNLESS(threads >= 1 && threads <= 64,
                       "WorkerGroup: threads must be in [1, 64], got " << threads);
  cores_.reserve(ownership.indices.size());
  for (const int k : ownership.indices) {
    cores_.emplace_back(context, k, reach::UniformSubinterval(k, ownership.subintervals));
  }
  for (int t = 1; t < threads; ++t) helpers_.emplace_back([this, t] { HelperLoop(t); });
}

WorkerGroup::~WorkerGroup() {
  {
    const std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  start_.notify_all();
  helpers_.clear();  // joins
}

void WorkerGroup::HelperLoop(int thread) {
  std::uint64_t seen = 0;
  for (;;) {
    std::function<void(int)> task;
    {
      std::unique_lock lock(mutex_);
      start_.wait(lock, [&] { return stopping_ || generation_ != seen; });
      if (stopping_) return;
      seen = generation_;
      task = task_;
    }
    task(thread);
    {
      const std::lock_guard lock(mutex_);
      --running_;
    }
    done_.notify_one();
  }
}

PlanResultData WorkerGroup::PlanOne(std::size_t j, const PlanRequestData& request,
                                    Clock::time_point deadline_at,
                                    const std::function<Clock::time_point()>& now,
                                    bool* unplanned) const {
  const WorkerCore& core = cores_[j];
  // A deadline_s the cores would refuse is theirs to name (kBadInput), not a deadline passed.
  const bool timed = std::isfinite(request.deadline_s) && request.deadline_s > 0.0;
  const Clock::time_point start = now();
  *unplanned = timed && start >= deadline_at;
  if (*unplanned) {
    PlanResultData late;
    late.request_id = request.request_id;
    late.worker_id = core.worker_id();
    late.kp_lo = core.kp().lo;
    late.kp_hi = core.kp().hi;
    late.status = planner::PlanStatus::kDeadline;
    late.detail = "not planned: the round's deadline had passed when this K_p's turn came";
    return late;
  }
  PlanRequestData budgeted = request;
  if (timed && request.solver == PlanRequestData::kIpopt) {
    const double left_s = std::chrono::duration<double>(deadline_at - start).count();
    budgeted.deadline_s = std::min(request.deadline_s, left_s);
  }
  return core.Handle(budgeted, deadline_at);
}

int WorkerGroup::Plan(const PlanRequestData& request, Clock::time_point deadline_at,
                      const std::function<void(PlanResultData&&)>& emit,
                      const std::function<Clock::time_point()>& now) {
  const int threads = this->threads();
  if (threads == 1 || cores_.size() == 1 || request.solver == PlanRequestData::kIpopt) {
    int unplanned = 0;
    for (std::size_t j = 0; j < cores_.size(); ++j) {
      bool late = false;
      PlanResultData r = PlanOne(j, request, deadline_at, now, &late);
      unplanned += late;
      emit(std::move(r));
    }
    return unplanned;
  }
  std::mutex emit_mutex;
  int unplanned = 0;
  std::exception_ptr failure;  // the first, rethrown once every thread is done
  auto run = [&](int thread) {
    for (std::size_t j = static_cast<std::size_t>(thread); j < cores_.size();
         j += static_cast<std::size_t>(threads)) {
      try {
        bool late = false;
        PlanResultData r = PlanOne(j, request, deadline_at, now, &late);
        const std::lock_guard lock(emit_mutex);
        unplanned += late;
        emit(std::move(r));
      } catch (...) {
        const std::lock_guard lock(emit_mutex);
        if (!failure) failure = std::current_exception();
      }
    }
  };
  {
    const std::lock_guard lock(mutex_);
    task_ = run;
    running_ = threads - 1;
    ++generation_;
  }
  start_.notify_all();
  run(0);
  std::unique_lock lock(mutex_);
  done_.wait(lock, [&] { return running_ == 0; });
  task_ = nullptr;
  if (failure) std::rethrow_exception(failure);
  return unplanned;
}

}  // namespace triprtd::online
