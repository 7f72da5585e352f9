// Online composition of the heel-strike reachable set X_R per (K̄h, K̄p): the cost of one
// planner subproblem's set. Run: build/tests/bench/reach_bench (needs no bundle: it uses the
// fixture fits of tests/fixtures/fits_rabbit.json). Prints, per call, the median and p99
// (counters median_us / p99_us over every timed call), the heap allocations per call and the
// generator counts.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include <benchmark/benchmark.h>

#include "support/allocation_counter.h"
#include "support/biped_fixtures.h"
#include "triprtd/common/rng.h"
#include "triprtd/reach/heel_strike_set.h"
#include "triprtd/stumble/stumble_io.h"

namespace triprtd::reach {
namespace {

const std::vector<stumble::StepLengthFit>& Fits() {
  static const std::vector<stumble::StepLengthFit> fits = [] {
    auto loaded =
        stumble::LoadFits(testing::SourceDir() / "tests" / "fixtures" / "fits_rabbit.json");
    if (!loaded) {
      // Run from the source root, or set TRIPRTD_SOURCE_DIR.
      std::fprintf(stderr, "reach_bench: %s\n", loaded.error().message.c_str());
      std::exit(2);
    }
    return std::move(*loaded);
  }();
  return fits;
}

// Cycles over every step length and (K̄h, K̄p) pair with q0 perturbed by up to ±2°.
void BM_ComposeHeelStrikeSet(benchmark::State& state) {
  const biped::BipedModel model(biped::RabbitParams());
  const HeelStrikeReach reach(model, Fits());
  Rng rng = MakeRng(11);
  std::vector<biped::Vec5> q0(reach.step_lengths() * 16);
  for (size_t i = 0; i < q0.size(); ++i) {
    q0[i] = reach.fit(static_cast<int>(i) % reach.step_lengths()).onset_state.q +
            UniformVector<5>(&rng, biped::Vec5::Constant(-0.035), biped::Vec5::Constant(0.035));
  }
  std::vector<double> micros;
  micros.reserve(1 << 16);
  long dependent = 0, independent = 0, poly = 0, buffer = 0, n = 0;
  std::uint64_t allocations = 0;
  int i = 0;
  for (auto _ : state) {
    const int s = i % reach.step_lengths(), pair = (i / reach.step_lengths()) % 100;
    const std::uint64_t allocated = testing::AllocationCount();
    const auto start = std::chrono::steady_clock::now();
    Result<HeelStrikeSet> set = reach.Compose(
        s, q0[i % q0.size()], UniformSubinterval(pair / 10, 10), UniformSubinterval(pair % 10, 10));
    const auto end = std::chrono::steady_clock::now();
    allocations += testing::AllocationCount() - allocated;
    micros.push_back(std::chrono::duration<double, std::micro>(end - start).count());
    benchmark::DoNotOptimize(set);
    dependent += set->xr.dependent();
    independent += set->xr.independent();
    poly += set->poly.dependent();
    buffer += set->buffer.g.cols();
    ++n;
    ++i;
  }
  std::sort(micros.begin(), micros.end());
  state.counters["median_us"] = micros[micros.size() / 2];
  state.counters["p99_us"] = micros[static_cast<size_t>(0.99 * (micros.size() - 1))];
  // Heap allocations per composition (tests/support/allocation_counter.h): the hot path's
  // allocation-free target is 0.
  state.counters["allocations"] = static_cast<double>(allocations) / n;
  state.counters["xr_dependent_gens"] = static_cast<double>(dependent) / n;
  state.counters["xr_independent_gens"] = static_cast<double>(independent) / n;
  state.counters["poly_gens"] = static_cast<double>(poly) / n;
  state.counters["buffer_gens"] = static_cast<double>(buffer) / n;
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ComposeHeelStrikeSet)->Unit(benchmark::kMicrosecond)->MinTime(2.0);

// The offline part, for scale: the five joint sets of one (K̄h, K̄p) from the fits.
void BM_JointSets(benchmark::State& state) {
  const stumble::StepLengthFit& fit = Fits()[5];
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        JointSetsFor(fit, UniformSubinterval(3, 10), UniformSubinterval(6, 10)));
  }
}
BENCHMARK(BM_JointSets)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace triprtd::reach

BENCHMARK_MAIN();
