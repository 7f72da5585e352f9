#pragma once
/// The arbiter's decision logic without DDS or clocks: it opens a plan request, screens the
/// workers' results as they arrive, and decides k_p* once all N have arrived or the deadline
/// has passed. Time is passed in (seconds on any monotonic clock), so the logic is a
/// deterministic function of its inputs and testable without sleeping.
///
/// Decision rule: among the accepted feasible results, the lowest cost; ties (within 1e-12)
/// go to the lowest K̄p subinterval index. For the zero cost that is "the first feasible K̄p
/// in order", the in-process experiment's choice (libs/experiment). DESIGN.md §5 says "ties →
/// largest margin"; the experiment measured that choice as worse (more plans that slip during
/// the step), and the distributed system must reproduce the experiment, so the index decides.
/// A feasible result that arrived in time is used even if other workers never answered: every
/// feasible result carries its own certificate (X_R(k_p*) ⊆ X_T for all of K̄h), so waiting
/// for the rest could only change which safe k_p is taken, never whether it is safe. With
/// missing results the choice may therefore differ from the complete-information one.
/// With no feasible result the decision is an explicit fallback that says why.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "triprtd/online/worker_core.h"
#include "triprtd/planner/planner.h"
#include "triprtd/reach/heel_strike_set.h"

namespace triprtd::online {

enum class OfferOutcome {
  kAccepted,
  kStale,      ///< not for the open request (old id, unknown id, or already decided)
  kDuplicate,  ///< this K̄p or this worker already answered the request
  kLate,       ///< arrived after the deadline
  kMalformed,  ///< non-finite field, unknown status, K̄p not configured, k_p* outside K̄p, …
};
const char* ToString(OfferOutcome outcome);

struct AcceptResult {
  OfferOutcome outcome = OfferOutcome::kMalformed;
  int kp_index = -1;   ///< the result's K̄p subinterval, when it matched one
  std::string reason;  ///< why it was rejected (empty when accepted)
  bool accepted() const { return outcome == OfferOutcome::kAccepted; }
};

struct Decision {
  enum Mode : int { kRecovery = 0, kFallback = 1 };
  std::uint64_t request_id = 0;
  std::uint32_t trial_id = 0;
  Mode mode = kFallback;
  double kp_star = 0;  ///< valid in kRecovery
  int kp_index = -1;   ///< K̄p subinterval of kp_star (-1 in kFallback)
  int worker_id = -1;  ///< whose result was taken (-1 in kFallback)
  double margin = 0;   ///< of kp_star [m]
  double cost = 0;     ///< φ(kp_star)
  int received = 0;    ///< accepted results
  int feasible = 0;    ///< of them feasible
  int missing = 0;     ///< subintervals without an accepted result
  /// Per K̄p subinterval: the accepted result's status, or nullopt if none was accepted.
  std::vector<std::optional<planner::PlanStatus>> statuses;
  std::string reason;    ///< fallback: why ("no feasible subproblem", "deadline: 7/10 results",
                         ///< "no results"); recovery: which result and from how many
  double elapsed_s = 0;  ///< from Begin to Decide [s]
  bool recovery() const { return mode == kRecovery; }
};

struct ArbiterStats {
  std::uint64_t accepted = 0;
  std::uint64_t stale = 0;  ///< includes Offer after Decide and repeated Decide calls
  std::uint64_t duplicate = 0;
  std::uint64_t late = 0;
  std::uint64_t malformed = 0;
  std::uint64_t decisions = 0;  ///< recovery and fallback
  std::uint64_t fallbacks = 0;
  std::uint64_t abandoned = 0;  ///< requests superseded by Begin before they were decided
};

class ArbiterCore {
 public:
  /// Cost difference below which two feasible results tie.
  static constexpr double kCostTieTolerance = 1e-12;
  /// How closely a result's K̄p must match a configured subinterval.
  static constexpr double kSubintervalTolerance = 1e-12;

  /// `subintervals` workers, worker i owning the uniform K̄p = [i/N, (i+1)/N]; results are
  /// accepted until `deadline_s` after Begin (inclusive). Request ids start at
  /// `first_request_id` (≥ 1; 0 means "none"), so a restarted arbiter can start past ids it
  /// used before. Throws ContractViolation for N < 1 or a deadline that is not finite and > 0.
  ArbiterCore(int subintervals, double deadline_s, std::uint64_t first_request_id = 1);

  /// Opens a new request and returns its id (monotonic, never reused). An open request that
  /// was not decided is abandoned: its results become stale. Throws for a non-finite `now_s`.
  std::uint64_t Begin(std::uint32_t trial_id, double now_s);

  /// Opens a new request under an id the caller chose (the arbiter service uses the
  /// StumbleEvent's, so every message of a round carries it); otherwise as Begin above.
  /// Ids need not be contiguous or increasing, but `request_id` must not be 0 nor the id of
  /// the open or last request (their results would count for the new one); later automatic
  /// ids continue past the largest id used. Throws ContractViolation for those and for a
  /// non-finite `now_s`.
  void Begin(std::uint64_t request_id, std::uint32_t trial_id, double now_s);

  /// Screens one result (see OfferOutcome); accepted ones are kept for Decide.
  AcceptResult Offer(const PlanResultData& result, double now_s);

  /// All N subintervals have an accepted result for the open request.
  bool Complete() const;
  /// The decision can no longer change, so Decide may be called now: Complete(), or the
  /// results so far choose K̄p j at cost 0 with every lower index in. Costs are never negative
  /// (all three of planner::Cost), so a missing result can at best tie at 0, and the tie goes
  /// to the lowest index, j. With the paper's zero cost the arbiter decides as soon as the
  /// first feasible K̄p in order is known, rather than waiting for the slowest worker; the
  /// decision is the one it would make with every result in.
  bool Settled() const;
  /// A request has begun and is not decided yet.
  bool open() const { return current_id_ != 0 && !decided_; }
  std::uint64_t current_request_id() const { return current_id_; }
  /// Absolute time after which results for the open request are late [s].
  double deadline_at_s() const { return begin_s_ + deadline_s_; }

  /// Decides the open request from what was accepted (callable before the deadline too).
  /// Once per request: a second call, or a call with no request, counts as stale and returns
  /// the earlier decision (or a "no request" fallback) without changing the statistics of
  /// decisions.
  Decision Decide(double now_s);

  const ArbiterStats& stats() const { return stats_; }
  int subintervals() const { return static_cast<int>(kp_.size()); }
  const reach::Subinterval& subinterval(int i) const { return kp_.at(i); }

 private:
  AcceptResult Reject(OfferOutcome outcome, std::string reason, int kp_index = -1);
  // The configured subinterval matching [lo, hi], or -1.
  int MatchSubinterval(double lo, double hi) const;
  // Empty if the result is well formed for subinterval `index`, else why not.
  std::string Malformation(const PlanResultData& r, int index) const;

  std::vector<reach::Subinterval> kp_;
  double deadline_s_;
  std::uint64_t next_id_;
  ArbiterStats stats_;

  // The open (or last) request.
  std::uint64_t current_id_ = 0;
  std::uint32_t trial_id_ = 0;
  double begin_s_ = 0;
  bool decided_ = false;
  std::vector<std::optional<PlanResultData>> results_;  ///< per K̄p
  std::vector<int> workers_;                            ///< worker ids that answered
  Decision last_decision_;
};

}  // namespace triprtd::online
