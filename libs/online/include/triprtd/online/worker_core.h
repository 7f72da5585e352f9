#pragma once
/// The planner worker's logic without DDS: one worker owns one K̄p subinterval and answers
/// plan requests for it. A request is the onset state q0, the step length and the predicted
/// K̄h; the answer is the paper's subproblem (17) on (K̄h, K̄p):
///   X_R = reach.Compose(step, q0, K̄h, K̄p),  X_C = X_T ⊖ buffer,  c(k_p) < 0,
/// with the request's step-safety constraints (the knee limits and the foot's clearance),
/// solved by the exact feasible set or Ipopt, plus the exact feasible set itself and the time
/// of each phase. The decision equals planner::PlanSubproblem's on the same inputs, bit for
/// bit (it runs the same functions in the same order), so the distributed system and the
/// in-process experiment agree.
///
/// Wire input is never trusted: anything malformed comes back as status kBadInput with a
/// `detail` that names the field; Handle does not throw for it.

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "triprtd/biped/state.h"
#include "triprtd/online/planning_context.h"
#include "triprtd/planner/planner.h"
#include "triprtd/reach/heel_strike_set.h"

namespace triprtd::online {

/// PlanRequest as the library sees it (the service converts the IDL struct at the edge).
struct PlanRequestData {
  enum SolverKind : int { kExact = 0, kIpopt = 1 };
  std::uint64_t request_id = 0;
  std::uint32_t trial_id = 0;
  biped::Vec5 q0 = biped::Vec5::Zero();  ///< onset configuration [rad]
  int step_length_index = 0;
  double kh_lo = 0, kh_hi = 1;  ///< predicted K̄h ⊆ [0, 1]
  planner::Cost::Kind cost_kind = planner::Cost::Kind::kZero;
  double preferred_kp = 0;  ///< used by Cost::Kind::kPreferred, in [0, 1]
  /// Solve budget [s], > 0: Ipopt's max_cpu_time. The exact path (tens of µs) is not cut
  /// short; the arbiter enforces arrival by its own deadline.
  double deadline_s = 0.075;
  SolverKind solver = kExact;
  /// The constraints over the whole step to certify with X_R ⊆ X_T (planner/step_safety.h).
  /// The obstacle's only where the trip has one: the services set it from the wire, which
  /// they fill from StepSafety::DefaultRequest unless told otherwise.
  planner::SafetyRequest safety;
};

/// PlanResult as the library sees it.
struct PlanResultData {
  std::uint64_t request_id = 0;
  int worker_id = 0;
  double kp_lo = 0, kp_hi = 0;  ///< this worker's K̄p
  planner::PlanStatus status = planner::PlanStatus::kBadInput;
  double kp_star = 0;  ///< valid when feasible
  double cost = 0;     ///< φ(kp_star) when feasible
  double margin = 0;   ///< min_i −c_i(kp_star) [m], > 0 when feasible
  /// The exact {k_p ∈ K̄p : c(k_p) < 0} as disjoint open intervals (empty when X_C is empty).
  std::vector<std::pair<double, double>> feasible_set;
  double reach_us = 0;       ///< composing X_R [µs]
  double constraint_us = 0;  ///< X_C, c(k_p) and the exact feasible set [µs]
  double solve_us = 0;       ///< the solver [µs]
  double total_us = 0;       ///< validation to answer [µs]
  std::string detail;        ///< why, when not feasible
  bool feasible() const { return status == planner::PlanStatus::kFeasible; }
};

class WorkerCore {
 public:
  /// `context` must outlive this. Throws ContractViolation for worker_id < 0 or a K̄p that is
  /// not a subinterval of [0, 1].
  WorkerCore(const PlanningContext& context, int worker_id, reach::Subinterval kp);

  int worker_id() const { return worker_id_; }
  const reach::Subinterval& kp() const { return kp_; }

  /// Plans one request. Reads the clock only to time the phases. `wall_deadline`: Ipopt also
  /// stops when the steady clock passes it (the round's deadline; the exact path is not cut).
  PlanResultData Handle(
      const PlanRequestData& request,
      std::optional<std::chrono::steady_clock::time_point> wall_deadline = std::nullopt) const;

 private:
  const PlanningContext& context_;
  int worker_id_;
  reach::Subinterval kp_;
};

}  // namespace triprtd::online
