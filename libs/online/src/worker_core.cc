#include "triprtd/online/worker_core.h"

#include <chrono>
#include <cmath>
#include <optional>
#include <sstream>

#include "triprtd/common/check.h"

namespace triprtd::online {
namespace {

using Clock = std::chrono::steady_clock;

double MicrosBetween(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::micro>(b - a).count();
}

std::string Number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Empty if the request is well formed, else what is wrong, naming the field first.
std::string Validate(const PlanRequestData& r, int step_lengths) {
  // 0 means "no round" on every topic (KneeCommand, SensorState): an answer to it could only
  // be matched to nothing.
  if (r.request_id == 0) return "request_id: 0 is not a planning round";
  for (int j = 0; j < biped::kNq; ++j) {
    if (!std::isfinite(r.q0[j])) {
      return "q0[" + std::to_string(j) + "] (" + biped::kCoordinateNames[j] +
             "): not finite (got " + Number(r.q0[j]) + ")";
    }
  }
  for (const auto& [value, name] : {std::pair{r.kh_lo, "kh_lo"}, std::pair{r.kh_hi, "kh_hi"}}) {
    if (!std::isfinite(value))
      return std::string(name) + ": not finite (got " + Number(value) + ")";
    if (value < 0.0 || value > 1.0)
      return std::string(name) + ": " + Number(value) + " is outside [0, 1]";
  }
  if (r.kh_lo > r.kh_hi) {
    return "kh_lo > kh_hi: [" + Number(r.kh_lo) + ", " + Number(r.kh_hi) + "] is inverted";
  }
  if (r.step_length_index < 0 || r.step_length_index >= step_lengths) {
    return "step_length_index: " + std::to_string(r.step_length_index) + " is not in [0, " +
           std::to_string(step_lengths) + ")";
  }
  if (!std::isfinite(r.deadline_s) || !(r.deadline_s > 0.0)) {
    return "deadline_s: must be finite and > 0 s, got " + Number(r.deadline_s);
  }
  switch (r.cost_kind) {
    case planner::Cost::Kind::kZero:
    case planner::Cost::Kind::kKneeWork: break;
    case planner::Cost::Kind::kPreferred:
      if (!std::isfinite(r.preferred_kp) || r.preferred_kp < 0.0 || r.preferred_kp > 1.0) {
        return "preferred_kp: must be in [0, 1], got " + Number(r.preferred_kp);
      }
      break;
    default: return "cost_kind: unknown value " + std::to_string(static_cast<int>(r.cost_kind));
  }
  if (r.solver != PlanRequestData::kExact && r.solver != PlanRequestData::kIpopt) {
    return "solver: unknown value " + std::to_string(static_cast<int>(r.solver));
  }
  return {};
}

planner::Cost CostFor(const PlanRequestData& r, const PlanningContext& context) {
  switch (r.cost_kind) {
    case planner::Cost::Kind::kPreferred: return planner::Cost::Preferred(r.preferred_kp);
    case planner::Cost::Kind::kKneeWork:
      return planner::Cost::KneeWork(
          context.fits()[r.step_length_index].joints[biped::kStanceKnee]);
    case planner::Cost::Kind::kZero: break;
  }
  return planner::Cost::Zero();
}

}  // namespace

WorkerCore::WorkerCore(const PlanningContext& context, int worker_id, reach::Subinterval kp)
    : context_(context), worker_id_(worker_id), kp_(kp) {
  TRIPRTD_THROW_UNLESS(worker_id >= 0, "WorkerCore: worker_id must be >= 0, got " << worker_id);
  if (Result<void> ok = kp.Check("WorkerCore: K_p"); !ok)
    throw ContractViolation(ok.error().message);
}

PlanResultData WorkerCore::Handle(const PlanRequestData& request,
                                  std::optional<Clock::time_point> wall_deadline) const {
  const Clock::time_point t0 = Clock::now();
  PlanResultData out;
  out.request_id = request.request_id;
  out.worker_id = worker_id_;
  out.kp_lo = kp_.lo;
  out.kp_hi = kp_.hi;
  auto finish = [&](Clock::time_point end) {
    out.total_us = MicrosBetween(t0, end);
    return out;
  };
  if (std::string bad = Validate(request, context_.step_lengths()); !bad.empty()) {
    out.status = planner::PlanStatus::kBadInput;
    out.detail = std::move(bad);
    return finish(Clock::now());
  }
  // Outside the onset region the sets were built and tested for the worker refuses (a plan
  // there would be a guess); the arbiter then falls back to the nominal knee.
  if (Result<void> in_region = context_.reach().CheckOnset(request.step_length_index, request.q0);
      !in_region) {
    out.status = planner::PlanStatus::kBadInput;
    out.detail = in_region.error().message;
    return finish(Clock::now());
  }
  try {
    const reach::Subinterval kh{request.kh_lo, request.kh_hi};
    Result<reach::HeelStrikeSet> set =
        context_.reach().Compose(request.step_length_index, request.q0, kh, kp_);
    const Clock::time_point t_reach = Clock::now();
    out.reach_us = MicrosBetween(t0, t_reach);
    if (!set) {
      out.status = planner::PlanStatus::kBadInput;
      out.detail = set.error().message;
      return finish(t_reach);
    }
    // From here on this mirrors planner::PlanSubproblem step by step (same calls, same order),
    // split only to time the phases and to keep the constraint for the feasible set.
    const targetset::ConvexPolygon& target = context_.target(request.step_length_index);
    if (target.vertices.size() < 3 || target.a.rows() < 3) {
      out.status = planner::PlanStatus::kBadInput;
      out.detail = "empty target set";
      return finish(Clock::now());
    }
    std::optional<planner::SafetyRows> safety;
    if (request.safety.any()) {
      Result<planner::SafetyRows> rows =
          context_.safety().Rows(request.step_length_index, request.q0, kh, kp_, request.safety);
      if (!rows) {
        out.status = planner::PlanStatus::kBadInput;
        out.detail = rows.error().message;
        return finish(Clock::now());
      }
      safety = std::move(*rows);
    }
    planner::ConstraintPolytope xc = planner::PontryaginDifference(target, set->buffer);
    if (xc.empty()) {
      out.status = planner::PlanStatus::kEmptyConstraintSet;
      out.detail = "X_T ⊖ buffer is empty: the k_p-independent part of X_R does not fit in X_T";
      out.constraint_us = MicrosBetween(t_reach, Clock::now());
      return finish(Clock::now());
    }
    const planner::Constraint constraint(*set, std::move(xc), safety ? &*safety : nullptr);
    const planner::FeasibleSet feasible = planner::FeasibleIntervals(constraint);
    out.feasible_set.assign(feasible.begin(), feasible.end());
    const planner::Cost cost = CostFor(request, context_);
    const Clock::time_point t_constraint = Clock::now();
    out.constraint_us = MicrosBetween(t_reach, t_constraint);

    planner::PlanResult plan;
    if (request.solver == PlanRequestData::kIpopt) {
      planner::IpoptSettings settings;
      settings.deadline = request.deadline_s;
      settings.wall_deadline = wall_deadline;
      plan = planner::IpoptSolver(settings).Solve(constraint, cost);
    } else {
      plan = planner::ExactSolver().Solve(constraint, cost);
    }
    const Clock::time_point t_solve = Clock::now();
    out.solve_us = MicrosBetween(t_constraint, t_solve);
    out.status = plan.status;
    out.kp_star = plan.k_p;
    out.cost = plan.cost;
    out.margin = plan.margin;
    out.detail.assign(plan.detail.data(), plan.detail.size());
    return finish(t_solve);
  } catch (const ContractViolation& error) {
    // Validation should leave nothing for the planner to refuse; if it still does, the input
    // is at fault and the worker must keep serving.
    PlanResultData bad;
    bad.request_id = out.request_id;
    bad.worker_id = out.worker_id;
    bad.kp_lo = out.kp_lo;
    bad.kp_hi = out.kp_hi;
    bad.reach_us = out.reach_us;
    out = std::move(bad);
    out.status = planner::PlanStatus::kBadInput;
    out.detail = std::string("rejected by the planner: ") + error.what();
    return finish(Clock::now());
  }
}

}  // namespace triprtd::online
