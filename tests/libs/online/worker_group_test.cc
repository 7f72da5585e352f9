// online::KpOwnership and WorkerGroup: which K̄p a planner_worker process owns (errors naming
// the flag), and the round planned on them — every owned K̄p in index order, each answer the
// WorkerCore's bit for bit, a K̄p whose turn comes at or after the deadline answered kDeadline
// unplanned (an injected clock), and Ipopt given what is left of the deadline.
#include "triprtd/online/worker_group.h"

#include <algorithm>
#include <bit>
#include <chrono>
#include <vector>

#include <gtest/gtest.h>

#include "online_fixtures.h"
#include "triprtd/common/check.h"

namespace triprtd::online {
namespace {

using Clock = WorkerGroup::Clock;
constexpr int kN = 10;

bool SameBits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

PlanRequestData Request(int s, int ih) {
  const PlanningContext& context = testing::FixtureContext();
  PlanRequestData r;
  r.request_id = 900 + 10 * s + ih;
  r.q0 = context.fits()[s].onset_state.q;
  r.step_length_index = s;
  const reach::Subinterval kh = reach::UniformSubinterval(ih, kN);
  r.kh_lo = kh.lo;
  r.kh_hi = kh.hi;
  return r;
}

TEST(OnlineKpOwnershipTest, InterleavedOwnershipCoversEveryKpOnce) {
  for (int processes = 1; processes <= kN; ++processes) {
    std::vector<int> owners(kN, 0);
    for (int p = 0; p < processes; ++p) {
      const Result<KpOwnership> o = KpOwnership::Interleaved(p, processes, kN);
      ASSERT_TRUE(o) << o.error().message;
      for (const int k : o->indices) {
        EXPECT_EQ(k % processes, p);
        ++owners[static_cast<std::size_t>(k)];
      }
    }
    for (int k = 0; k < kN; ++k) EXPECT_EQ(owners[static_cast<std::size_t>(k)], 1) << k;
  }
  EXPECT_EQ(KpOwnership::Interleaved(1, 5, kN)->Describe(), "K_p 1, 6 of 10");
}

TEST(OnlineKpOwnershipTest, RefusalsNameTheFlag) {
  auto starts = [](const Result<KpOwnership>& r, const std::string& prefix) {
    return !r && r.error().message.starts_with(prefix);
  };
  EXPECT_TRUE(starts(KpOwnership::Explicit({}, kN), "--kp-indices: names no"));
  EXPECT_TRUE(starts(KpOwnership::Explicit({3, 10}, kN), "--kp-indices: 10 is not in [0, 10)"));
  EXPECT_TRUE(starts(KpOwnership::Explicit({-1}, kN, "--worker-id"), "--worker-id: -1"));
  EXPECT_TRUE(starts(KpOwnership::Explicit({4, 2, 4}, kN), "--kp-indices: 4 is named twice"));
  EXPECT_TRUE(starts(KpOwnership::Explicit({0}, 0), "--subintervals"));
  EXPECT_TRUE(starts(KpOwnership::Interleaved(0, 11, kN), "--processes: 11"));
  EXPECT_TRUE(starts(KpOwnership::Interleaved(3, 3, kN), "--process: 3"));
  EXPECT_EQ(KpOwnership::Explicit({7, 2, 5}, kN)->indices, (std::vector<int>{2, 5, 7}));
  EXPECT_THROW(WorkerGroup(testing::FixtureContext(), KpOwnership{kN, {11}}), ContractViolation);
}

// With 1 thread the answers come in index order; with 3 (K̄p j on thread j mod 3) in any order,
// one emit at a time — each still its WorkerCore's, bit for bit.
class OnlineWorkerGroupThreadsTest : public ::testing::TestWithParam<int> {};

TEST_P(OnlineWorkerGroupThreadsTest, PlansEveryOwnedKpAsItsWorkerCore) {
  const PlanningContext& context = testing::FixtureContext();
  WorkerGroup group(context, *KpOwnership::Interleaved(0, 3, kN), GetParam());  // K̄p 0, 3, 6, 9
  EXPECT_EQ(group.threads(), GetParam());
  int feasible = 0;
  for (int s = 0; s < context.step_lengths(); ++s) {
    for (int ih = 0; ih < kN; ih += 3) {
      const PlanRequestData request = Request(s, ih);
      std::vector<PlanResultData> got;
      int in_emit = 0, overlapping = 0;
      const int unplanned =
          group.Plan(request, Clock::now() + std::chrono::hours(1), [&](PlanResultData&& r) {
            overlapping += in_emit++ > 0;
            got.push_back(std::move(r));
            --in_emit;
          });
      EXPECT_EQ(unplanned, 0);
      EXPECT_EQ(overlapping, 0) << "emit was called from two threads at once";
      ASSERT_EQ(got.size(), 4u);
      if (GetParam() > 1) {
        std::sort(got.begin(), got.end(), [](const PlanResultData& a, const PlanResultData& b) {
          return a.worker_id < b.worker_id;
        });
      }
      for (std::size_t j = 0; j < got.size(); ++j) {
        const int k = group.ownership().indices[j];
        const PlanResultData want =
            WorkerCore(context, k, reach::UniformSubinterval(k, kN)).Handle(request);
        EXPECT_EQ(got[j].worker_id, k);
        EXPECT_EQ(got[j].status, want.status);
        EXPECT_TRUE(SameBits(got[j].kp_star, want.kp_star));
        EXPECT_EQ(got[j].feasible_set, want.feasible_set);
        feasible += want.feasible();
      }
    }
  }
  EXPECT_GT(feasible, 0);
}
INSTANTIATE_TEST_SUITE_P(Threads, OnlineWorkerGroupThreadsTest, ::testing::Values(1, 3));

TEST(OnlineWorkerGroupTest, RefusesAThreadCountOutOfRange) {
  EXPECT_THROW(WorkerGroup(testing::FixtureContext(), *KpOwnership::Explicit({1}, kN), 0),
               ContractViolation);
  EXPECT_THROW(WorkerGroup(testing::FixtureContext(), *KpOwnership::Explicit({1}, kN), 65),
               ContractViolation);
}

// The clock passes the deadline after the second K̄p: the third and fourth are not started.
TEST(OnlineWorkerGroupTest, KpsWhoseTurnComesAtTheDeadlineAreAnsweredUnplanned) {
  WorkerGroup group(testing::FixtureContext(), *KpOwnership::Explicit({1, 2, 3, 4}, kN));
  const Clock::time_point t0{};
  const Clock::time_point deadline = t0 + std::chrono::milliseconds(75);
  int calls = 0;
  auto clock = [&] { return t0 + std::chrono::milliseconds(calls++ < 2 ? 10 : 75); };
  std::vector<PlanResultData> got;
  const int unplanned = group.Plan(
      Request(2, 5), deadline, [&](PlanResultData&& r) { got.push_back(std::move(r)); }, clock);
  EXPECT_EQ(unplanned, 2);
  ASSERT_EQ(got.size(), 4u);
  for (int j = 0; j < 4; ++j) EXPECT_EQ(got[j].worker_id, j + 1);
  EXPECT_NE(got[0].status, planner::PlanStatus::kDeadline);
  EXPECT_NE(got[1].status, planner::PlanStatus::kDeadline);
  for (int j = 2; j < 4; ++j) {
    EXPECT_EQ(got[j].status, planner::PlanStatus::kDeadline);
    EXPECT_EQ(got[j].reach_us, 0.0);
    EXPECT_NE(got[j].detail.find("deadline had passed"), std::string::npos) << got[j].detail;
  }
}

// Ipopt on a wall-clock deadline already past stops before its first start: kDeadline, and the
// K̄p after it is not started at all.
TEST(OnlineWorkerGroupTest, IpoptStopsAtTheRoundsWallClockDeadline) {
  WorkerGroup group(testing::FixtureContext(), *KpOwnership::Explicit({0, 5}, kN));
  PlanRequestData request = Request(3, 4);
  request.solver = PlanRequestData::kIpopt;
  const Clock::time_point deadline = Clock::now() + std::chrono::microseconds(1);
  int calls = 0;
  auto clock = [&] { return calls++ == 0 ? deadline - std::chrono::microseconds(1) : deadline; };
  std::vector<PlanResultData> got;
  EXPECT_EQ(group.Plan(
                request, deadline, [&](PlanResultData&& r) { got.push_back(std::move(r)); }, clock),
            1);
  ASSERT_EQ(got.size(), 2u);
  // The first K̄p was started a microsecond before the deadline; by its first Ipopt start the
  // steady clock is past it (unless its X_C is empty: then nothing is solved).
  if (got[0].status != planner::PlanStatus::kEmptyConstraintSet) {
    EXPECT_EQ(got[0].status, planner::PlanStatus::kDeadline) << got[0].detail;
  }
  EXPECT_EQ(got[1].status, planner::PlanStatus::kDeadline);
}

}  // namespace
}  // namespace triprtd::online
