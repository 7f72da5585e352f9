// Online composition of the heel-strike reachable set X_R per (K̄h, K̄p): the cost of one
// planner subproblem's set. Run: build/tests/bench/reach_bench (needs no bundle: it uses the
// fixture fits of tests/fixtures/fits_rabbit.json). Prints, per call, the median and p99
// (counters median_us / p99_us over every timed call) and the generator counts.
#include <algorithm>
#include <chrono>
#include <vector>

#include <benchmark/benchmark.h>

#include "support/biped_fixtures.h"
#include "triprtd/common/rng.h"
#include "triprtd/reach/heel_strike_set.h"
#include "triprtd/stumble/stumble_io.h"

namespace triprtd::reach {
namespace {

const std::vector<stumble::StepLengthFit>& Fits() {
  static const std::vector<stumble::StepLengthFit> fits =
      *stumble::LoadFits(testing::SourceDir() / "tests" / "fixtures" / "fits_rabbit.json");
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
  int i = 0;
  for (auto _ : state) {
    const int s = i % reach.step_lengths(), pair = (i / reach.step_lengths()) % 100;
    const auto start = std::chrono::steady_clock::now();
    Result<HeelStrikeSet> set = reach.Compose(
        s, q0[i % q0.size()], UniformSubinterval(pair / 10, 10), UniformSubinterval(pair % 10, 10));
    micros.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start)
            .count());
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
