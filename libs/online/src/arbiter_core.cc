#include "triprtd/online/arbiter_core.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "triprtd/common/check.h"

namespace triprtd::online {
namespace {

bool KnownStatus(planner::PlanStatus s) {
  switch (s) {
    case planner::PlanStatus::kFeasible:
    case planner::PlanStatus::kEmptyConstraintSet:
    case planner::PlanStatus::kInfeasible:
    case planner::PlanStatus::kDeadline:
    case planner::PlanStatus::kBadInput: return true;
  }
  return false;
}

std::string Fraction(int received, int total) {
  return std::to_string(received) + "/" + std::to_string(total) + " results";
}

}  // namespace

const char* ToString(OfferOutcome outcome) {
  switch (outcome) {
    case OfferOutcome::kAccepted: return "accepted";
    case OfferOutcome::kStale: return "stale";
    case OfferOutcome::kDuplicate: return "duplicate";
    case OfferOutcome::kLate: return "late";
    case OfferOutcome::kMalformed: return "malformed";
  }
  return "unknown";
}

ArbiterCore::ArbiterCore(int subintervals, double deadline_s, std::uint64_t first_request_id)
    : deadline_s_(deadline_s), next_id_(first_request_id) {
  TRIPRTD_THROW_UNLESS(subintervals >= 1,
                       "ArbiterCore: subintervals must be >= 1, got " << subintervals);
  TRIPRTD_THROW_UNLESS(std::isfinite(deadline_s) && deadline_s > 0.0,
                       "ArbiterCore: deadline_s must be finite and > 0, got " << deadline_s);
  TRIPRTD_THROW_UNLESS(first_request_id >= 1,
                       "ArbiterCore: request ids start at >= 1 (0 means none)");
  for (int i = 0; i < subintervals; ++i) kp_.push_back(reach::UniformSubinterval(i, subintervals));
}

std::uint64_t ArbiterCore::Begin(std::uint32_t trial_id, double now_s) {
  TRIPRTD_THROW_UNLESS(std::isfinite(now_s),
                       "ArbiterCore::Begin: now_s is not finite (" << now_s << ")");
  TRIPRTD_THROW_UNLESS(next_id_ != 0, "ArbiterCore::Begin: request ids exhausted");
  if (open()) ++stats_.abandoned;
  current_id_ = next_id_++;
  trial_id_ = trial_id;
  begin_s_ = now_s;
  decided_ = false;
  results_.assign(kp_.size(), std::nullopt);
  workers_.clear();
  return current_id_;
}

void ArbiterCore::Begin(std::uint64_t request_id, std::uint32_t trial_id, double now_s) {
  TRIPRTD_THROW_UNLESS(std::isfinite(now_s),
                       "ArbiterCore::Begin: now_s is not finite (" << now_s << ")");
  TRIPRTD_THROW_UNLESS(request_id != 0, "ArbiterCore::Begin: request id 0 means none");
  TRIPRTD_THROW_UNLESS(request_id != current_id_, "ArbiterCore::Begin: request id "
                                                      << request_id << " is the current request's");
  if (open()) ++stats_.abandoned;
  current_id_ = request_id;
  // Automatic ids stay unused: past every id seen (0, "exhausted", after the largest).
  if (next_id_ != 0 && request_id >= next_id_) next_id_ = request_id + 1;
  trial_id_ = trial_id;
  begin_s_ = now_s;
  decided_ = false;
  results_.assign(kp_.size(), std::nullopt);
  workers_.clear();
}

AcceptResult ArbiterCore::Reject(OfferOutcome outcome, std::string reason, int kp_index) {
  switch (outcome) {
    case OfferOutcome::kStale: ++stats_.stale; break;
    case OfferOutcome::kDuplicate: ++stats_.duplicate; break;
    case OfferOutcome::kLate: ++stats_.late; break;
    case OfferOutcome::kMalformed: ++stats_.malformed; break;
    case OfferOutcome::kAccepted: break;
  }
  return AcceptResult{outcome, kp_index, std::move(reason)};
}

int ArbiterCore::MatchSubinterval(double lo, double hi) const {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return -1;
  const int n = subintervals();
  const double scaled = std::round(lo * n);
  if (scaled < 0.0 || scaled >= n) return -1;
  const int i = static_cast<int>(scaled);
  const bool match = std::abs(kp_[i].lo - lo) <= kSubintervalTolerance &&
                     std::abs(kp_[i].hi - hi) <= kSubintervalTolerance;
  return match ? i : -1;
}

std::string ArbiterCore::Malformation(const PlanResultData& r, int index) const {
  if (index < 0) {
    std::ostringstream s;
    s << "K_p [" << r.kp_lo << ", " << r.kp_hi << "] is not one of the " << subintervals()
      << " configured subintervals";
    return s.str();
  }
  if (!KnownStatus(r.status)) return "unknown status " + std::to_string(static_cast<int>(r.status));
  // Worker i owns K̄p i (--worker-id I --subintervals N): an answer for another worker's
  // subinterval is not this worker's to give, whatever arrives first.
  if (r.worker_id != index) {
    return "worker_id " + std::to_string(r.worker_id) + " does not own K_p subinterval " +
           std::to_string(index);
  }
  for (const auto& [value, name] :
       {std::pair{r.kp_star, "kp_star"}, std::pair{r.cost, "cost"}, std::pair{r.margin, "margin"},
        std::pair{r.reach_us, "reach_us"}, std::pair{r.constraint_us, "constraint_us"},
        std::pair{r.solve_us, "solve_us"}, std::pair{r.total_us, "total_us"}}) {
    if (!std::isfinite(value)) return std::string(name) + " is not finite";
  }
  for (const auto& [lo, hi] : r.feasible_set) {
    if (!std::isfinite(lo) || !std::isfinite(hi)) return "feasible_set has a non-finite bound";
  }
  if (r.feasible()) {
    const reach::Subinterval& k = kp_[index];
    if (r.kp_star < k.lo || r.kp_star > k.hi) {
      std::ostringstream s;
      s << "feasible kp_star " << r.kp_star << " outside its K_p [" << k.lo << ", " << k.hi << "]";
      return s.str();
    }
    // A feasible plan certifies X_R(k_p*) ⊂ X_T with room: a non-positive margin contradicts it.
    if (!(r.margin > 0.0)) return "feasible with margin " + std::to_string(r.margin) + " <= 0";
  }
  return {};
}

AcceptResult ArbiterCore::Offer(const PlanResultData& result, double now_s) {
  TRIPRTD_THROW_UNLESS(std::isfinite(now_s),
                       "ArbiterCore::Offer: now_s is not finite (" << now_s << ")");
  if (current_id_ == 0 || result.request_id != current_id_) {
    return Reject(OfferOutcome::kStale, "request " + std::to_string(result.request_id) +
                                            " is not the open request " +
                                            std::to_string(current_id_));
  }
  if (decided_) {
    return Reject(OfferOutcome::kStale,
                  "request " + std::to_string(current_id_) + " is already decided");
  }
  const int index = MatchSubinterval(result.kp_lo, result.kp_hi);
  if (now_s > deadline_at_s()) {
    std::ostringstream s;
    s << "arrived " << now_s - begin_s_ << " s after Begin, deadline " << deadline_s_ << " s";
    return Reject(OfferOutcome::kLate, s.str(), index);
  }
  if (std::string bad = Malformation(result, index); !bad.empty()) {
    return Reject(OfferOutcome::kMalformed, std::move(bad), index);
  }
  if (results_[index]) {
    return Reject(OfferOutcome::kDuplicate,
                  "K_p subinterval " + std::to_string(index) + " already answered", index);
  }
  if (std::find(workers_.begin(), workers_.end(), result.worker_id) != workers_.end()) {
    return Reject(OfferOutcome::kDuplicate,
                  "worker " + std::to_string(result.worker_id) + " already answered", index);
  }
  results_[index] = result;
  workers_.push_back(result.worker_id);
  ++stats_.accepted;
  return AcceptResult{OfferOutcome::kAccepted, index, {}};
}

bool ArbiterCore::Complete() const {
  return current_id_ != 0 &&
         std::all_of(results_.begin(), results_.end(), [](const auto& r) { return r.has_value(); });
}

bool ArbiterCore::Settled() const {
  if (!open()) return false;
  if (Complete()) return true;
  for (const std::optional<PlanResultData>& r : results_) {
    if (!r) return false;  // a missing index below any winner could take it
    if (!r->feasible()) continue;
    // The first feasible index in order: it wins for good only at cost 0.
    return r->cost == 0.0;
  }
  return false;
}

Decision ArbiterCore::Decide(double now_s) {
  TRIPRTD_THROW_UNLESS(std::isfinite(now_s),
                       "ArbiterCore::Decide: now_s is not finite (" << now_s << ")");
  if (!open()) {
    ++stats_.stale;
    if (current_id_ != 0) return last_decision_;
    Decision none;
    none.missing = subintervals();
    none.statuses.assign(kp_.size(), std::nullopt);
    none.reason = "no request";
    return none;
  }
  Decision d;
  d.request_id = current_id_;
  d.trial_id = trial_id_;
  d.elapsed_s = now_s - begin_s_;
  d.statuses.assign(kp_.size(), std::nullopt);
  double best_cost = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < results_.size(); ++i) {
    const std::optional<PlanResultData>& r = results_[i];
    if (!r) continue;
    ++d.received;
    d.statuses[i] = r->status;
    if (r->feasible()) {
      ++d.feasible;
      best_cost = std::min(best_cost, r->cost);
    }
  }
  d.missing = subintervals() - d.received;
  // Lowest index whose cost ties the minimum (two passes, so the tie is with the minimum
  // itself, not a chain of near-ties).
  for (size_t i = 0; i < results_.size() && d.feasible > 0; ++i) {
    const std::optional<PlanResultData>& r = results_[i];
    if (!r || !r->feasible() || r->cost > best_cost + kCostTieTolerance) continue;
    d.mode = Decision::kRecovery;
    d.kp_star = r->kp_star;
    d.kp_index = static_cast<int>(i);
    d.worker_id = r->worker_id;
    d.margin = r->margin;
    d.cost = r->cost;
    d.reason = "K_p subinterval " + std::to_string(i) + ", lowest cost of " +
               std::to_string(d.feasible) + " feasible, " + Fraction(d.received, subintervals());
    break;
  }
  if (d.mode == Decision::kFallback) {
    if (d.received == 0) {
      d.reason = "no results";
    } else if (d.missing == 0) {
      d.reason = "no feasible subproblem";
    } else if (now_s >= deadline_at_s()) {
      d.reason = "deadline: " + Fraction(d.received, subintervals());
    } else {
      d.reason = "decided before the deadline: " + Fraction(d.received, subintervals());
    }
    ++stats_.fallbacks;
  }
  ++stats_.decisions;
  decided_ = true;
  last_decision_ = d;
  return d;
}

}  // namespace triprtd::online
