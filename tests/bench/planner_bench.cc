// Planner subproblem cost on the library's sets (fixtures fits_rabbit.json and
// targetsets_rabbit.json): one subproblem = compose X_R + X_C + solve, on the exact path and
// on Ipopt, and the paper's sequential sweep of the 10 K̄p subproblems of one K̄h in one process
// (the baseline for the distributed planner). Per-call median and p99 are the counters.
// Run: build/tests/bench/planner_bench
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include <benchmark/benchmark.h>

#include "support/allocation_counter.h"
#include "support/biped_fixtures.h"
#include "triprtd/planner/planner.h"
#include "triprtd/planner/step_safety.h"
#include "triprtd/stumble/stumble_io.h"
#include "triprtd/targetset/target_set_io.h"

namespace triprtd::planner {
namespace {

struct Data {
  biped::BipedModel model{biped::RabbitParams()};
  std::vector<stumble::StepLengthFit> fits;
  std::vector<targetset::TargetSet> targets;
  std::unique_ptr<reach::HeelStrikeReach> reach;
  std::unique_ptr<StepSafety> safety;  // the tracker's envelope, and an obstacle of 3 cm
  Data() {
    const std::filesystem::path dir = testing::SourceDir() / "tests" / "fixtures";
    auto loaded_fits = stumble::LoadFits(dir / "fits_rabbit.json");
    auto loaded_targets = targetset::LoadTargetSets(dir / "targetsets_rabbit.json");
    if (!loaded_fits || !loaded_targets) {
      // Run from the source root, or set TRIPRTD_SOURCE_DIR.
      std::fprintf(stderr, "planner_bench: %s\n",
                   (!loaded_fits ? loaded_fits.error() : loaded_targets.error()).message.c_str());
      std::exit(2);
    }
    fits = std::move(*loaded_fits);
    targets = std::move(*loaded_targets);
    reach = std::make_unique<reach::HeelStrikeReach>(model, fits);
    // The default trip's obstacle: 3 cm above the toe, lifted for 0.07 s (≈ 0.1 step times).
    safety = std::make_unique<StepSafety>(model, fits, tracking::KneeEnvelope{},
                                          std::vector<ObstacleGeometry>(fits.size(), {0.03, 0.07}));
  }
};
const Data& D() {
  static const Data data;
  return data;
}

void Percentiles(benchmark::State& state, std::vector<double>& micros) {
  std::sort(micros.begin(), micros.end());
  state.counters["median_us"] = micros[micros.size() / 2];
  state.counters["p99_us"] = micros[static_cast<size_t>(0.99 * (micros.size() - 1))];
}

// One subproblem, cycling over every step length, K̄h and K̄p; kSafety: with the knee limits
// and the foot's clearance (step_safety.h) certified too.
template <bool kIpopt, bool kSafety = false>
void BM_Subproblem(benchmark::State& state) {
  const Data& d = D();
  const ExactSolver exact;
  const IpoptSolver ipopt;
  const Solver& solver = kIpopt ? static_cast<const Solver&>(ipopt) : exact;
  std::vector<double> micros;
  int i = 0, feasible = 0;
  std::uint64_t allocations = 0;
  for (auto _ : state) {
    const int s = i % 10, kh = (i / 10) % 10, kp = (i / 100) % 10;
    const std::uint64_t allocated = testing::AllocationCount();
    const auto start = std::chrono::steady_clock::now();
    const reach::HeelStrikeSet set =
        *d.reach->Compose(s, d.fits[s].onset_state.q, reach::UniformSubinterval(kh, 10),
                          reach::UniformSubinterval(kp, 10));
    PlanResult plan;
    if constexpr (kSafety) {
      const SafetyRows rows =
          *d.safety->Rows(s, d.fits[s].onset_state.q, reach::UniformSubinterval(kh, 10),
                          reach::UniformSubinterval(kp, 10), d.safety->DefaultRequest());
      plan = PlanSubproblem(set, d.targets[s].target, Cost::Zero(), solver, &rows);
    } else {
      plan = PlanSubproblem(set, d.targets[s].target, Cost::Zero(), solver);
    }
    const auto end = std::chrono::steady_clock::now();
    allocations += testing::AllocationCount() - allocated;
    micros.push_back(std::chrono::duration<double, std::micro>(end - start).count());
    feasible += plan.feasible();
    benchmark::DoNotOptimize(plan);
    ++i;
  }
  Percentiles(state, micros);
  state.counters["feasible_fraction"] = static_cast<double>(feasible) / i;
  // Heap allocations per subproblem (compose + X_C + solve; tests/support/allocation_counter.h).
  state.counters["allocations"] = static_cast<double>(allocations) / i;
}
BENCHMARK(BM_Subproblem<false>)
    ->Name("BM_Subproblem_Exact")
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(2.0);
BENCHMARK(BM_Subproblem<false, true>)
    ->Name("BM_Subproblem_ExactWithStepSafety")
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(2.0);
BENCHMARK(BM_Subproblem<true>)
    ->Name("BM_Subproblem_Ipopt")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(300);
BENCHMARK(BM_Subproblem<true, true>)
    ->Name("BM_Subproblem_IpoptWithStepSafety")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(300);

// The step-safety rows alone (knee limits over its slices, clearance over its slices), and
// per slice.
void BM_StepSafetyRows(benchmark::State& state) {
  const Data& d = D();
  std::vector<double> micros;
  int i = 0;
  for (auto _ : state) {
    const int s = i % 10, kh = (i / 10) % 10, kp = (i / 100) % 10;
    const auto start = std::chrono::steady_clock::now();
    const Result<SafetyRows> rows =
        d.safety->Rows(s, d.fits[s].onset_state.q, reach::UniformSubinterval(kh, 10),
                       reach::UniformSubinterval(kp, 10), d.safety->DefaultRequest());
    micros.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start)
            .count());
    benchmark::DoNotOptimize(rows);
    ++i;
  }
  Percentiles(state, micros);
  const StepSafetySettings& st = d.safety->settings();
  state.counters["knee_slices"] = st.knee_slices;
  state.counters["clearance_slices"] = st.clearance_slices;
  state.counters["median_ns_per_slice"] =
      1e3 * state.counters["median_us"] / (st.knee_slices + st.clearance_slices);
}
BENCHMARK(BM_StepSafetyRows)->Unit(benchmark::kMicrosecond)->MinTime(2.0);

// The paper's way: for one K̄h, the 10 K̄p subproblems one after another.
template <bool kIpopt>
void BM_SequentialSweep(benchmark::State& state) {
  const Data& d = D();
  const ExactSolver exact;
  const IpoptSolver ipopt;
  const Solver& solver = kIpopt ? static_cast<const Solver&>(ipopt) : exact;
  std::vector<double> micros;
  int i = 0;
  for (auto _ : state) {
    const int s = i % 10, kh = (i / 10) % 10;
    const auto start = std::chrono::steady_clock::now();
    int feasible = 0;
    for (int kp = 0; kp < 10; ++kp) {
      const reach::HeelStrikeSet set =
          *d.reach->Compose(s, d.fits[s].onset_state.q, reach::UniformSubinterval(kh, 10),
                            reach::UniformSubinterval(kp, 10));
      feasible += PlanSubproblem(set, d.targets[s].target, Cost::Zero(), solver).feasible();
    }
    micros.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start)
            .count());
    benchmark::DoNotOptimize(feasible);
    ++i;
  }
  Percentiles(state, micros);
}
BENCHMARK(BM_SequentialSweep<false>)
    ->Name("BM_SequentialSweep_Exact")
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(2.0);
BENCHMARK(BM_SequentialSweep<true>)
    ->Name("BM_SequentialSweep_Ipopt")
    ->Unit(benchmark::kMillisecond)
    ->Iterations(30);

}  // namespace
}  // namespace triprtd::planner

BENCHMARK_MAIN();
