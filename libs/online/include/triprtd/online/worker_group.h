#pragma once
/// One planner_worker process's share of the round (DESIGN.md §5): the K̄p subintervals it
/// owns — 1 to all N of them — each a WorkerCore, planned in index order, each answer handed
/// out as soon as it is solved (the arbiter may settle on an early K̄p before the rest are in).
/// The exact path may be split over several threads of the process (K̄p j on thread j mod T);
/// an Ipopt round always runs on the calling thread alone, because Ipopt 3.11.9 with MUMPS must
/// never solve in two threads of a process at once.
///
/// The round's deadline is wall time on the steady clock, from the StumbleEvent's arrival: a
/// K̄p not started by then is answered kDeadline without planning, and Ipopt gets what is left
/// as its CPU budget and the deadline itself as its wall-clock limit, so a process that shares
/// a core cannot overrun the arbiter's deadline by being slow.

#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "triprtd/common/result.h"
#include "triprtd/online/planning_context.h"
#include "triprtd/online/worker_core.h"

namespace triprtd::online {

/// Which K̄p subintervals of the uniform grid of `subintervals` one process owns (indices in
/// [0, subintervals), distinct, ascending).
struct KpOwnership {
  int subintervals = 10;
  std::vector<int> indices;

  /// Explicit indices (a `--kp-indices` list; sorted here). Errors name `flag` and the index.
  static Result<KpOwnership> Explicit(std::vector<int> indices, int subintervals,
                                      const std::string& flag = "--kp-indices");
  /// Process `process` of `processes` owns every k ≡ process (mod processes): K̄p 0 and 1 are
  /// planned at once by two processes, so an early feasible K̄p settles the round early.
  /// Errors name --process / --processes.
  static Result<KpOwnership> Interleaved(int process, int processes, int subintervals);

  /// "K_p 0, 2, 4 of 10".
  std::string Describe() const;
};

class WorkerGroup {
 public:
  using Clock = std::chrono::steady_clock;

  /// `context` must outlive this; `ownership` must come from KpOwnership's factories and
  /// `threads` be in [1, 64] (ContractViolation otherwise). With `threads` > 1 the group starts
  /// threads − 1 helper threads that an exact-path round is split over.
  WorkerGroup(const PlanningContext& context, const KpOwnership& ownership, int threads = 1);
  ~WorkerGroup();
  WorkerGroup(const WorkerGroup&) = delete;
  WorkerGroup& operator=(const WorkerGroup&) = delete;

  const std::vector<WorkerCore>& cores() const { return cores_; }
  const KpOwnership& ownership() const { return ownership_; }
  int threads() const { return static_cast<int>(helpers_.size()) + 1; }

  /// Plans `request` on every owned K̄p in index order and calls `emit` with each answer as
  /// soon as it is ready (one call at a time, also with several threads). A K̄p whose turn
  /// comes at or after `deadline_at` is answered kDeadline unplanned; an Ipopt request gets
  /// min(request.deadline_s, time left) as its CPU budget and `deadline_at` as its wall-clock
  /// limit. `now` is the clock (tests inject one; with threads > 1 it is called from each).
  /// Returns how many K̄p were answered kDeadline unplanned. Not reentrant: one round at a time.
  int Plan(const PlanRequestData& request, Clock::time_point deadline_at,
           const std::function<void(PlanResultData&&)>& emit,
           const std::function<Clock::time_point()>& now = &Clock::now);

 private:
  // Plans K̄p j; true in `*unplanned` when its turn came after the deadline.
  PlanResultData PlanOne(std::size_t j, const PlanRequestData& request,
                         Clock::time_point deadline_at,
                         const std::function<Clock::time_point()>& now, bool* unplanned) const;
  void HelperLoop(int thread);

  KpOwnership ownership_;
  std::vector<WorkerCore> cores_;
  // The helpers wait for a new round (`generation_`), run `task_` for their thread index and
  // count themselves out (`running_`).
  std::mutex mutex_;
  std::condition_variable start_, done_;
  std::function<void(int)> task_;
  std::uint64_t generation_ = 0;
  int running_ = 0;
  bool stopping_ = false;
  std::vector<std::jthread> helpers_;  // last: joined before the rest goes
};

}  // namespace triprtd::online
