// The hot path without the heap: composing X_R (reach::HeelStrikeReach::Compose) and solving
// the subproblem on the exact path (PlanSubproblem with ExactSolver, every cost, with and without
// the step-safety rows) allocate nothing, counted by interposing malloc
// (tests/support/allocation_counter.h) over every step length, K̄h and K̄p of the fixtures with
// perturbed onsets — feasible, infeasible and empty-X_C outcomes alike.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "support/allocation_counter.h"
#include "support/biped_fixtures.h"
#include "triprtd/common/rng.h"
#include "triprtd/planner/planner.h"
#include "triprtd/planner/step_safety.h"
#include "triprtd/stumble/stumble_io.h"
#include "triprtd/targetset/target_set_io.h"

namespace triprtd::planner {
namespace {

TEST(AllocationCounterTest, CountsHeapAllocations) {
  // The oracle must see an allocation, or a 0 below would mean nothing.
  const std::uint64_t before = testing::AllocationCount();
  auto block = std::make_unique<std::vector<double>>(1000, 1.0);
  EXPECT_GE(testing::AllocationCount() - before, 2u);
  EXPECT_EQ(block->size(), 1000u);
}

TEST(PlannerAllocationTest, ComposeAndExactSolveAllocateNothing) {
  const std::filesystem::path dir = testing::SourceDir() / "tests" / "fixtures";
  Result<std::vector<stumble::StepLengthFit>> fits = stumble::LoadFits(dir / "fits_rabbit.json");
  Result<std::vector<targetset::TargetSet>> targets =
      targetset::LoadTargetSets(dir / "targetsets_rabbit.json");
  ASSERT_TRUE(fits) << fits.error().message;
  ASSERT_TRUE(targets) << targets.error().message;
  const biped::BipedModel model(biped::RabbitParams());
  const reach::HeelStrikeReach reach(model, *fits);
  const StepSafety safety(model, *fits, tracking::KneeEnvelope{},
                          std::vector<ObstacleGeometry>(fits->size(), {0.03, 0.07}));
  const std::array<Cost, 3> costs = {Cost::Zero(), Cost::Preferred(0.3),
                                     Cost::KneeWork((*fits)[0].joints[biped::kStanceKnee])};
  const ExactSolver solver;
  Rng rng = MakeRng(19);
  std::vector<biped::Vec5> q0;
  for (int s = 0; s < reach.step_lengths(); ++s) {
    for (int i = 0; i < 4; ++i) {
      q0.push_back(reach.fit(s).onset_state.q + UniformVector<5>(&rng, biped::Vec5::Constant(-0.03),
                                                                 biped::Vec5::Constant(0.03)));
    }
  }
  std::array<int, 5> statuses{};
  std::uint64_t allocations = 0;
  int calls = 0;
  for (int s = 0; s < reach.step_lengths(); ++s) {
    const targetset::ConvexPolygon& target = (*targets)[s].target;
    for (int pair = 0; pair < 100; ++pair) {
      const reach::Subinterval kh = reach::UniformSubinterval(pair / 10, 10);
      const reach::Subinterval kp = reach::UniformSubinterval(pair % 10, 10);
      const biped::Vec5& onset = q0[static_cast<size_t>(4 * s + pair % 4)];
      const Cost& cost = costs[static_cast<size_t>(pair % 3)];
      const std::uint64_t before = testing::AllocationCount();
      const Result<reach::HeelStrikeSet> set = reach.Compose(s, onset, kh, kp);
      if (!set) {
        ADD_FAILURE() << set.error().message;
        continue;
      }
      // Every other call with the constraints over the whole step.
      const Result<SafetyRows> rows = safety.Rows(s, onset, kh, kp, safety.DefaultRequest());
      if (!rows) {
        ADD_FAILURE() << rows.error().message;
        continue;
      }
      const PlanResult plan =
          PlanSubproblem(*set, target, cost, solver, pair % 2 == 0 ? &*rows : nullptr);
      allocations += testing::AllocationCount() - before;
      ++statuses[static_cast<size_t>(plan.status)];
      ++calls;
    }
  }
  EXPECT_EQ(calls, 100 * reach.step_lengths());
  EXPECT_EQ(allocations, 0u) << "heap allocations over " << calls << " compose + solve calls";
  // Not vacuous: the loop went through the solver's outcomes, not one early exit.
  EXPECT_GT(statuses[static_cast<size_t>(PlanStatus::kFeasible)], 0);
  EXPECT_GT(statuses[static_cast<size_t>(PlanStatus::kInfeasible)] +
                statuses[static_cast<size_t>(PlanStatus::kEmptyConstraintSet)],
            0);
  EXPECT_EQ(statuses[static_cast<size_t>(PlanStatus::kBadInput)], 0);
}

}  // namespace
}  // namespace triprtd::planner
