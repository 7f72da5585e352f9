// ArbiterCore: the decision rule (lowest cost, ties to the lowest K̄p), every rejection
// (stale, duplicate, late, malformed), the fallbacks, and 1000 random scenarios in which
// results are shuffled, duplicated, dropped, delayed and corrupted — the decision must equal
// the one computed from the valid results alone.
#include "triprtd/online/arbiter_core.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "support/biped_fixtures.h"
#include "triprtd/common/check.h"
#include "triprtd/common/rng.h"

namespace triprtd::online {
namespace {

constexpr int kN = 10;
constexpr double kDeadline = 0.1;  // [s]
const double kNan = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

PlanResultData Result(std::uint64_t id, int index, bool feasible, double cost = 0.0, int n = kN) {
  const reach::Subinterval k = reach::UniformSubinterval(index, n);
  PlanResultData r;
  r.request_id = id;
  r.worker_id = index;
  r.kp_lo = k.lo;
  r.kp_hi = k.hi;
  r.status = feasible ? planner::PlanStatus::kFeasible : planner::PlanStatus::kInfeasible;
  if (feasible) {
    r.kp_star = k.mid();
    r.cost = cost;
    r.margin = 0.01 + 0.001 * index;
    r.feasible_set = {{k.lo, k.hi}};
  }
  r.total_us = 50;
  return r;
}

TEST(OnlineArbiterCoreTest, LowestCostWinsAndTiesGoToTheLowestIndex) {
  ArbiterCore arbiter(kN, kDeadline);
  struct Case {
    double cost5, cost7;
    int expected;
  };
  // 7 cheaper beyond the tolerance; 7 within the tolerance either way; 5 cheaper.
  for (const Case& c : {Case{0.2, 0.1, 7}, Case{0.2, 0.2 + 5e-13, 5}, Case{0.2, 0.2 - 5e-13, 5},
                        Case{0.1, 0.2, 5}}) {
    const std::uint64_t id = arbiter.Begin(1, 0.0);
    for (int i = 0; i < kN; ++i) {
      const bool feasible = i == 2 || i == 5 || i == 7;
      const double cost = i == 5 ? c.cost5 : i == 7 ? c.cost7 : 0.5;
      ASSERT_TRUE(arbiter.Offer(Result(id, i, feasible, cost), 0.01).accepted());
    }
    ASSERT_TRUE(arbiter.Complete());
    const Decision d = arbiter.Decide(0.02);
    ASSERT_TRUE(d.recovery()) << d.reason;
    EXPECT_EQ(d.kp_index, c.expected) << c.cost5 << " " << c.cost7;
    EXPECT_EQ(d.worker_id, c.expected);
    EXPECT_EQ(d.kp_star, reach::UniformSubinterval(c.expected, kN).mid());
    EXPECT_EQ(d.request_id, id);
    EXPECT_EQ(d.received, kN);
    EXPECT_EQ(d.feasible, 3);
    EXPECT_EQ(d.missing, 0);
    EXPECT_NEAR(d.elapsed_s, 0.02, 1e-15);
  }
  // The zero cost: the first feasible in K̄p order, as the in-process experiment.
  const std::uint64_t id = arbiter.Begin(2, 1.0);
  for (int i = kN - 1; i >= 0; --i) arbiter.Offer(Result(id, i, i == 3 || i == 6 || i == 8), 1.01);
  const Decision d = arbiter.Decide(1.02);
  EXPECT_EQ(d.kp_index, 3);
  EXPECT_EQ(d.trial_id, 2u);
  ASSERT_EQ(d.statuses.size(), static_cast<size_t>(kN));
  EXPECT_EQ(d.statuses[3], planner::PlanStatus::kFeasible);
  EXPECT_EQ(d.statuses[4], planner::PlanStatus::kInfeasible);
}

TEST(OnlineArbiterCoreTest, RequestIdsAreMonotonicAndOldOnesAreStale) {
  ArbiterCore arbiter(kN, kDeadline);
  EXPECT_EQ(arbiter.Offer(Result(1, 0, true), 0.0).outcome, OfferOutcome::kStale);  // nothing open
  const std::uint64_t a = arbiter.Begin(1, 0.0);
  const std::uint64_t b = arbiter.Begin(1, 0.0);  // abandons a
  EXPECT_GT(b, a);
  EXPECT_EQ(arbiter.stats().abandoned, 1u);
  const AcceptResult old = arbiter.Offer(Result(a, 0, true), 0.01);
  EXPECT_EQ(old.outcome, OfferOutcome::kStale);
  EXPECT_NE(old.reason.find("not the open request"), std::string::npos);
  EXPECT_EQ(arbiter.Offer(Result(b + 1, 0, true), 0.01).outcome, OfferOutcome::kStale);
  EXPECT_EQ(arbiter.Offer(Result(0, 0, true), 0.01).outcome, OfferOutcome::kStale);
  EXPECT_TRUE(arbiter.Offer(Result(b, 0, true), 0.01).accepted());
  EXPECT_EQ(arbiter.stats().stale, 4u);
  EXPECT_EQ(arbiter.stats().accepted, 1u);
  std::uint64_t last = b;
  for (int k = 0; k < 100; ++k) {
    const std::uint64_t next = arbiter.Begin(1, 0.0);
    EXPECT_EQ(next, last + 1);
    last = next;
  }
  ArbiterCore restarted(kN, kDeadline, 5000);
  EXPECT_EQ(restarted.Begin(1, 0.0), 5000u);
  EXPECT_EQ(restarted.Begin(1, 0.0), 5001u);
}

TEST(OnlineArbiterCoreTest, DuplicatesAndAnswersForAnotherWorkersKpAreRejected) {
  ArbiterCore arbiter(kN, kDeadline);
  const std::uint64_t id = arbiter.Begin(1, 0.0);
  // Worker 7 claiming K̄p 3 before worker 3 has answered: not its subinterval, so malformed
  // (the bad-input test once saw such an answer win because it arrived first).
  PlanResultData early_impostor = Result(id, 3, true, 0.0);
  early_impostor.worker_id = 7;
  const AcceptResult a = arbiter.Offer(early_impostor, 0.005);
  EXPECT_EQ(a.outcome, OfferOutcome::kMalformed);
  EXPECT_NE(a.reason.find("worker_id 7 does not own K_p subinterval 3"), std::string::npos)
      << a.reason;
  ASSERT_TRUE(arbiter.Offer(Result(id, 4, true, 0.3), 0.01).accepted());
  // The same K̄p from another worker, with a better cost: refused.
  PlanResultData other = Result(id, 4, true, 0.0);
  other.worker_id = 11;
  EXPECT_EQ(arbiter.Offer(other, 0.02).outcome, OfferOutcome::kMalformed);
  // Worker 4 again, now claiming K̄p 5.
  PlanResultData impostor = Result(id, 5, true, 0.0);
  impostor.worker_id = 4;
  EXPECT_EQ(arbiter.Offer(impostor, 0.02).outcome, OfferOutcome::kMalformed);
  EXPECT_EQ(arbiter.Offer(Result(id, 4, true, 0.3), 0.03).outcome, OfferOutcome::kDuplicate);
  EXPECT_EQ(arbiter.stats().duplicate, 1u);
  EXPECT_EQ(arbiter.stats().malformed, 3u);
  const Decision d = arbiter.Decide(kDeadline);
  EXPECT_TRUE(d.recovery());
  EXPECT_EQ(d.kp_index, 4);
  EXPECT_DOUBLE_EQ(d.cost, 0.3);
  EXPECT_EQ(d.received, 1);
  EXPECT_EQ(d.missing, kN - 1);
}

TEST(OnlineArbiterCoreTest, ResultsAfterTheDeadlineAreLate) {
  ArbiterCore arbiter(kN, kDeadline);
  const std::uint64_t id = arbiter.Begin(1, 10.0);
  EXPECT_DOUBLE_EQ(arbiter.deadline_at_s(), 10.0 + kDeadline);
  EXPECT_TRUE(arbiter.Offer(Result(id, 0, false), 10.0 + kDeadline).accepted());  // inclusive
  const AcceptResult late = arbiter.Offer(Result(id, 1, true), 10.0 + kDeadline + 1e-9);
  EXPECT_EQ(late.outcome, OfferOutcome::kLate);
  EXPECT_EQ(late.kp_index, 1);
  EXPECT_EQ(arbiter.stats().late, 1u);
  const Decision d = arbiter.Decide(10.5);
  EXPECT_FALSE(d.recovery());
  EXPECT_EQ(d.reason, "deadline: 1/10 results");
  EXPECT_FALSE(d.statuses[1].has_value());
}

TEST(OnlineArbiterCoreTest, MalformedResultsAreRejected) {
  ArbiterCore arbiter(kN, kDeadline);
  const std::uint64_t id = arbiter.Begin(1, 0.0);
  std::vector<std::pair<const char*, PlanResultData>> bad;
  auto add = [&](const char* what, auto mutate) {
    PlanResultData r = Result(id, 6, true, 0.1);
    mutate(r);
    bad.emplace_back(what, r);
  };
  add("K_p off the grid", [](PlanResultData& r) {
    r.kp_lo = 0.65;
    r.kp_hi = 0.75;
  });
  add("K_p too wide", [](PlanResultData& r) { r.kp_hi = 0.8; });
  add("K_p beyond [0, 1]", [](PlanResultData& r) {
    r.kp_lo = 1.0;
    r.kp_hi = 1.1;
  });
  add("K_p below 0", [](PlanResultData& r) {
    r.kp_lo = -0.1;
    r.kp_hi = 0.0;
  });
  add("K_p NaN", [](PlanResultData& r) { r.kp_lo = kNan; });
  add("k_p* above K_p", [](PlanResultData& r) { r.kp_star = 0.75; });
  add("k_p* below K_p", [](PlanResultData& r) { r.kp_star = 0.5999; });
  add("k_p* NaN", [](PlanResultData& r) { r.kp_star = kNan; });
  add("cost NaN", [](PlanResultData& r) { r.cost = kNan; });
  add("margin inf", [](PlanResultData& r) { r.margin = kInf; });
  add("feasible, margin 0", [](PlanResultData& r) { r.margin = 0.0; });
  add("timing NaN", [](PlanResultData& r) { r.total_us = kNan; });
  add("feasible set NaN", [](PlanResultData& r) { r.feasible_set = {{0.6, kNan}}; });
  add("unknown status", [](PlanResultData& r) { r.status = static_cast<planner::PlanStatus>(42); });
  add("negative worker", [](PlanResultData& r) { r.worker_id = -3; });
  for (const auto& [what, r] : bad) {
    const AcceptResult a = arbiter.Offer(r, 0.01);
    EXPECT_EQ(a.outcome, OfferOutcome::kMalformed) << what;
    EXPECT_FALSE(a.reason.empty()) << what;
  }
  EXPECT_EQ(arbiter.stats().malformed, bad.size());
  // None of them took K̄p 6's place; an infeasible result's k_p* is not checked (it means nothing).
  PlanResultData infeasible = Result(id, 6, false);
  infeasible.kp_star = 0.0;
  EXPECT_TRUE(arbiter.Offer(infeasible, 0.02).accepted());
  EXPECT_EQ(arbiter.stats().accepted, 1u);
}

TEST(OnlineArbiterCoreTest, FallbacksSayWhy) {
  ArbiterCore arbiter(kN, kDeadline);
  // All infeasible.
  std::uint64_t id = arbiter.Begin(1, 0.0);
  for (int i = 0; i < kN; ++i) arbiter.Offer(Result(id, i, false), 0.01);
  Decision d = arbiter.Decide(0.02);
  EXPECT_EQ(d.mode, Decision::kFallback);
  EXPECT_EQ(d.reason, "no feasible subproblem");
  EXPECT_EQ(d.kp_index, -1);
  EXPECT_EQ(d.received, kN);
  EXPECT_EQ(d.feasible, 0);
  // Seven infeasible by the deadline.
  id = arbiter.Begin(2, 1.0);
  for (int i = 0; i < 7; ++i) arbiter.Offer(Result(id, i, false), 1.05);
  EXPECT_FALSE(arbiter.Complete());
  d = arbiter.Decide(1.0 + kDeadline);
  EXPECT_EQ(d.reason, "deadline: 7/10 results");
  EXPECT_EQ(d.missing, 3);
  // Nothing at all.
  arbiter.Begin(3, 2.0);
  d = arbiter.Decide(2.0 + kDeadline);
  EXPECT_EQ(d.reason, "no results");
  EXPECT_EQ(d.missing, kN);
  // Decided early on an incomplete, infeasible set.
  id = arbiter.Begin(4, 3.0);
  arbiter.Offer(Result(id, 0, false), 3.01);
  d = arbiter.Decide(3.02);
  EXPECT_EQ(d.reason, "decided before the deadline: 1/10 results");
  EXPECT_EQ(arbiter.stats().decisions, 4u);
  EXPECT_EQ(arbiter.stats().fallbacks, 4u);
}

TEST(OnlineArbiterCoreTest, AFeasibleResultInTimeIsUsedEvenIfOthersAreMissing) {
  ArbiterCore arbiter(kN, kDeadline);
  const std::uint64_t id = arbiter.Begin(1, 0.0);
  arbiter.Offer(Result(id, 1, false), 0.01);
  arbiter.Offer(Result(id, 8, true), 0.02);
  arbiter.Offer(Result(id, 3, true), 0.5);  // late: would have won, but does not count
  const Decision d = arbiter.Decide(0.5);
  ASSERT_TRUE(d.recovery());
  EXPECT_EQ(d.kp_index, 8);
  EXPECT_EQ(d.received, 2);
  EXPECT_EQ(d.missing, 8);
  EXPECT_EQ(arbiter.stats().fallbacks, 0u);
}

TEST(OnlineArbiterCoreTest, DecideOncePerRequest) {
  ArbiterCore arbiter(kN, kDeadline);
  Decision none = arbiter.Decide(0.0);
  EXPECT_EQ(none.reason, "no request");
  EXPECT_EQ(arbiter.stats().stale, 1u);
  EXPECT_EQ(arbiter.stats().decisions, 0u);
  const std::uint64_t id = arbiter.Begin(1, 0.0);
  arbiter.Offer(Result(id, 2, true), 0.01);
  const Decision first = arbiter.Decide(0.02);
  ASSERT_TRUE(first.recovery());
  EXPECT_FALSE(arbiter.open());
  // A second call returns the same decision (a repeat must not flip a recovery to a fallback).
  const Decision second = arbiter.Decide(0.5);
  EXPECT_EQ(second.request_id, first.request_id);
  EXPECT_EQ(second.mode, first.mode);
  EXPECT_EQ(second.kp_star, first.kp_star);
  EXPECT_EQ(arbiter.Offer(Result(id, 3, true), 0.03).outcome, OfferOutcome::kStale);
  EXPECT_EQ(arbiter.stats().stale, 3u);
  EXPECT_EQ(arbiter.stats().decisions, 1u);
}

TEST(OnlineArbiterCoreTest, ConstructionAndClocksAreChecked) {
  EXPECT_THROW(ArbiterCore(0, kDeadline), ContractViolation);
  EXPECT_THROW(ArbiterCore(kN, 0.0), ContractViolation);
  EXPECT_THROW(ArbiterCore(kN, kNan), ContractViolation);
  EXPECT_THROW(ArbiterCore(kN, kInf), ContractViolation);
  EXPECT_THROW(ArbiterCore(kN, kDeadline, 0), ContractViolation);
  ArbiterCore arbiter(kN, kDeadline);
  EXPECT_THROW(arbiter.Begin(1, kNan), ContractViolation);
  const std::uint64_t id = arbiter.Begin(1, 0.0);
  EXPECT_THROW(arbiter.Offer(Result(id, 0, true), kInf), ContractViolation);
  EXPECT_THROW(arbiter.Decide(kNan), ContractViolation);
}

TEST(OnlineArbiterCoreTest, BeginWithTheCallersIdMakesOtherIdsStale) {
  ArbiterCore arbiter(kN, kDeadline);
  arbiter.Begin(std::uint64_t{41}, 3, 0.0);  // e.g. the StumbleEvent's request id
  EXPECT_EQ(arbiter.current_request_id(), 41u);
  EXPECT_TRUE(arbiter.open());
  EXPECT_EQ(arbiter.Offer(Result(40, 1, true), 0.01).outcome, OfferOutcome::kStale);
  EXPECT_TRUE(arbiter.Offer(Result(41, 1, true), 0.01).accepted());
  const Decision d = arbiter.Decide(0.02);
  ASSERT_TRUE(d.recovery()) << d.reason;
  EXPECT_EQ(d.request_id, 41u);
  EXPECT_EQ(d.trial_id, 3u);
  // A smaller id than before is allowed (a restarted simulator); the last round's results
  // are then stale, and the automatic ids continue past the largest id used.
  arbiter.Begin(std::uint64_t{7}, 4, 1.0);
  EXPECT_EQ(arbiter.Offer(Result(41, 2, true), 1.01).outcome, OfferOutcome::kStale);
  EXPECT_EQ(arbiter.Begin(5, 2.0), 42u);
  EXPECT_EQ(arbiter.stats().abandoned, 1u);
  // 0 and the current id are refused; so is a non-finite clock.
  EXPECT_THROW(arbiter.Begin(std::uint64_t{0}, 1, 3.0), ContractViolation);
  EXPECT_THROW(arbiter.Begin(std::uint64_t{42}, 1, 3.0), ContractViolation);
  EXPECT_THROW(arbiter.Begin(std::uint64_t{43}, 1, kNan), ContractViolation);
  EXPECT_EQ(arbiter.current_request_id(), 42u);
}

// ---- random scenarios ----

struct Expected {
  bool recovery = false;
  int kp_index = -1;
  double kp_star = 0, cost = 0, margin = 0;
  int received = 0, feasible = 0;
  std::vector<std::optional<planner::PlanStatus>> statuses;
};

// The rule written out independently of ArbiterCore.
Expected Reference(const std::vector<std::optional<PlanResultData>>& valid) {
  Expected e;
  e.statuses.assign(valid.size(), std::nullopt);
  double best = kInf;
  for (size_t i = 0; i < valid.size(); ++i) {
    if (!valid[i]) continue;
    ++e.received;
    e.statuses[i] = valid[i]->status;
    if (valid[i]->feasible()) {
      ++e.feasible;
      best = std::min(best, valid[i]->cost);
    }
  }
  for (size_t i = 0; i < valid.size(); ++i) {
    if (valid[i] && valid[i]->feasible() && valid[i]->cost <= best + 1e-12) {
      e.recovery = true;
      e.kp_index = static_cast<int>(i);
      e.kp_star = valid[i]->kp_star;
      e.cost = valid[i]->cost;
      e.margin = valid[i]->margin;
      break;
    }
  }
  return e;
}

TEST(OnlineArbiterCoreTest, RandomScenariosDecideFromTheValidResultsAlone) {
  Rng rng = MakeRng(2024);
  auto chance = [&](double p) { return UniformScalar(&rng, 0.0, 1.0) < p; };
  auto pick = [&](int n) { return std::min(n - 1, static_cast<int>(UniformScalar(&rng, 0.0, n))); };
  const planner::PlanStatus not_feasible[] = {
      planner::PlanStatus::kInfeasible, planner::PlanStatus::kEmptyConstraintSet,
      planner::PlanStatus::kDeadline, planner::PlanStatus::kBadInput};
  ArbiterCore arbiter(kN, kDeadline);
  std::uint64_t offered = 0, valid_total = 0, recoveries = 0;
  for (int scenario = 0; scenario < 1000; ++scenario) {
    const double t0 = 10.0 * scenario;
    const std::uint64_t id = arbiter.Begin(static_cast<std::uint32_t>(scenario), t0);
    struct Arrival {
      double t;
      PlanResultData r;
    };
    std::vector<Arrival> arrivals;
    std::vector<std::optional<PlanResultData>> valid(kN);
    for (int i = 0; i < kN; ++i) {
      const reach::Subinterval k = reach::UniformSubinterval(i, kN);
      PlanResultData v = Result(id, i, chance(0.3));
      if (v.feasible()) {
        v.cost = 0.25 * pick(3) + (chance(0.5) ? UniformScalar(&rng, -4e-13, 4e-13) : 0.0);
        v.kp_star = UniformScalar(&rng, k.lo, k.hi);
        v.margin = UniformScalar(&rng, 1e-4, 0.05);
      } else {
        v.status = not_feasible[pick(4)];
      }
      const double fate = UniformScalar(&rng, 0.0, 1.0);
      const bool in_time = fate < 0.8, late = fate >= 0.9;  // else dropped
      const double t = in_time ? t0 + UniformScalar(&rng, 0.0, kDeadline)
                               : t0 + kDeadline + UniformScalar(&rng, 1e-6, 0.05);
      if (in_time || late) arrivals.push_back({t, v});
      if (in_time) valid[i] = v;
      // Duplicates only after the original (what came first is what counts).
      if (in_time && chance(0.3)) {
        PlanResultData copy = v;
        if (chance(0.5)) {  // a conflicting copy that would win if it counted
          copy.status = planner::PlanStatus::kFeasible;
          copy.cost = -1.0;
          copy.kp_star = k.mid();
          copy.margin = 1.0;
        }
        arrivals.push_back({t + UniformScalar(&rng, 1e-9, 0.05), copy});
      }
      if (in_time && chance(0.2)) {  // this worker again, claiming another K̄p
        const int j = (i + 1 + pick(kN - 1)) % kN;
        PlanResultData impostor = Result(id, j, true, -1.0);
        impostor.worker_id = i;
        arrivals.push_back({t + UniformScalar(&rng, 1e-9, 0.05), impostor});
      }
      if (chance(0.2)) {  // stale: the previous request, or one not yet issued
        PlanResultData stale = v;
        stale.request_id = chance(0.5) ? id - 1 : id + 1 + pick(5);
        stale.cost = -1.0;
        arrivals.push_back({t0 + UniformScalar(&rng, 0.0, kDeadline), stale});
      }
      if (chance(0.2)) {  // malformed, at any time, even before the original
        PlanResultData bad = v;
        bad.status = planner::PlanStatus::kFeasible;
        bad.cost = -1.0;
        bad.margin = 0.01;
        bad.kp_star = k.mid();
        switch (pick(4)) {
          case 0: bad.kp_star = k.hi + 0.01; break;
          case 1: bad.kp_lo += 0.03; break;
          case 2: bad.margin = kNan; break;
          default: bad.margin = -0.01; break;
        }
        arrivals.push_back({t0 + UniformScalar(&rng, 0.0, kDeadline), bad});
      }
    }
    std::shuffle(arrivals.begin(), arrivals.end(), rng);  // ties in time in any order
    std::stable_sort(arrivals.begin(), arrivals.end(),
                     [](const Arrival& a, const Arrival& b) { return a.t < b.t; });
    const ArbiterStats before = arbiter.stats();
    for (const Arrival& a : arrivals) arbiter.Offer(a.r, a.t);
    offered += arrivals.size();
    const Decision d = arbiter.Decide(t0 + kDeadline + 0.06);
    const Expected e = Reference(valid);
    const ArbiterStats& after = arbiter.stats();
    ASSERT_EQ(d.recovery(), e.recovery) << "scenario " << scenario << ": " << d.reason;
    ASSERT_EQ(d.kp_index, e.kp_index) << "scenario " << scenario;
    ASSERT_EQ(d.kp_star, e.kp_star) << "scenario " << scenario;
    ASSERT_EQ(d.cost, e.cost) << "scenario " << scenario;
    ASSERT_EQ(d.margin, e.margin) << "scenario " << scenario;
    ASSERT_EQ(d.received, e.received) << "scenario " << scenario;
    ASSERT_EQ(d.feasible, e.feasible) << "scenario " << scenario;
    ASSERT_EQ(d.missing, kN - e.received) << "scenario " << scenario;
    ASSERT_EQ(d.statuses, e.statuses) << "scenario " << scenario;
    ASSERT_EQ(after.accepted - before.accepted, static_cast<std::uint64_t>(e.received))
        << "scenario " << scenario;
    if (!e.recovery) {
      const std::string want = e.received == 0 ? "no results"
                               : e.received == kN
                                   ? "no feasible subproblem"
                                   : "deadline: " + std::to_string(e.received) + "/10 results";
      ASSERT_EQ(d.reason, want) << "scenario " << scenario;
    }
    valid_total += e.received;
    recoveries += e.recovery;
  }
  const ArbiterStats& s = arbiter.stats();
  EXPECT_EQ(s.accepted + s.stale + s.duplicate + s.late + s.malformed, offered);
  EXPECT_EQ(s.accepted, valid_total);
  EXPECT_EQ(s.decisions, 1000u);
  EXPECT_EQ(s.decisions - s.fallbacks, recoveries);
  EXPECT_GT(s.stale, 0u);
  EXPECT_GT(s.duplicate, 0u);
  EXPECT_GT(s.late, 0u);
  EXPECT_GT(s.malformed, 0u);
  testing::ReportMeasured("results offered", static_cast<double>(offered));
  testing::ReportMeasured("recoveries (of 1000)", static_cast<double>(recoveries));
  std::cout << "[ measured ] stale " << s.stale << ", duplicate " << s.duplicate << ", late "
            << s.late << ", malformed " << s.malformed << std::endl;
}

}  // namespace
}  // namespace triprtd::online

namespace triprtd::online {
namespace {

// Settled: deciding at the first moment it holds gives the decision made with every result in,
// over 2000 random arrival orders with zero-cost feasible results (the paper's cost) and with
// positive costs (where only Complete settles).
TEST(OnlineArbiterCoreTest, SettledDecisionsEqualTheDecisionWithEveryResult) {
  Rng rng = MakeRng(77);
  int early = 0;
  for (int scenario = 0; scenario < 2000; ++scenario) {
    const bool zero_cost = scenario % 2 == 0;
    std::vector<PlanResultData> results;
    for (int i = 0; i < kN; ++i) {
      const bool feasible = UniformScalar(&rng, 0.0, 1.0) < 0.3;
      results.push_back(Result(0, i, feasible, zero_cost ? 0.0 : UniformScalar(&rng, 0.0, 1.0)));
    }
    std::vector<int> order(kN);
    for (int i = 0; i < kN; ++i) order[i] = i;
    for (int i = kN - 1; i > 0; --i)
      std::swap(order[i], order[static_cast<int>(UniformScalar(&rng, 0.0, i + 1.0)) % (i + 1)]);
    ArbiterCore all(kN, kDeadline), settled(kN, kDeadline);
    const std::uint64_t a = all.Begin(1, 0.0), b = settled.Begin(1, 0.0);
    std::optional<Decision> first;
    int arrived = 0;
    for (int i : order) {
      PlanResultData r = results[i];
      r.request_id = a;
      all.Offer(r, 0.01);
      r.request_id = b;
      if (!first) {
        settled.Offer(r, 0.01);
        ++arrived;
        if (settled.Settled()) first = settled.Decide(0.01);
      }
    }
    ASSERT_TRUE(first.has_value()) << "every result in settles";
    if (!zero_cost) {
      EXPECT_EQ(arrived, kN);  // with positive costs only Complete settles
    }
    early += arrived < kN;
    const Decision full = all.Decide(0.02);
    ASSERT_EQ(first->mode, full.mode) << scenario;
    ASSERT_EQ(first->kp_index, full.kp_index) << scenario;
    ASSERT_EQ(first->kp_star, full.kp_star) << scenario;
  }
  testing::ReportMeasured("settled_before_every_result_of_2000", early);
  EXPECT_GT(early, 500);
}

}  // namespace
}  // namespace triprtd::online
