// Biped model and simulator speed. Run: build/tests/bench/biped_bench
// (prints median, p99 and mean over repetitions; the targets are in the README).
#include <algorithm>
#include <cmath>
#include <vector>

#include <benchmark/benchmark.h>

#include <Eigen/Cholesky>

#include "spd_solve_internal.h"
#include "support/biped_fixtures.h"
#include "triprtd/biped/hybrid_simulator.h"
#include "triprtd/biped/joint_pd_controller.h"

namespace triprtd::biped {
namespace {

double Percentile99(const std::vector<double>& v) {
  std::vector<double> sorted = v;
  std::sort(sorted.begin(), sorted.end());
  const std::size_t index = static_cast<std::size_t>(0.99 * static_cast<double>(sorted.size() - 1));
  return sorted[index];
}

// A pool of seeded random states so the branch predictor and caches see varied inputs.
struct StatePool {
  std::vector<Vec5> q, qd;
  StatePool() {
    Rng rng = MakeRng(2024);
    for (int i = 0; i < 256; ++i) {
      q.push_back(testing::RandomConfiguration(&rng));
      qd.push_back(testing::RandomVelocity(&rng));
    }
  }
};

void BM_DynamicsTerms(benchmark::State& state) {
  const BipedModel model(RabbitParams());
  const StatePool pool;
  std::size_t i = 0;
  for (auto _ : state) {
    const DynamicsTerms d = model.Dynamics(pool.q[i & 255], pool.qd[i & 255], true);
    benchmark::DoNotOptimize(d);
    ++i;
  }
  state.SetItemsProcessed(state.iterations());
}

void BM_ForwardDynamics(benchmark::State& state) {
  const BipedModel model(RabbitParams());
  const StatePool pool;
  const Torques u = Torques::Constant(10.0);
  std::size_t i = 0;
  for (auto _ : state) {
    const Vec5 qdd = model.ForwardDynamics(pool.q[i & 255], pool.qd[i & 255], u, true);
    benchmark::DoNotOptimize(qdd);
    ++i;
  }
  state.SetItemsProcessed(state.iterations());
}

// The hot-path SPD solve against Eigen's LLT on the same matrices (compare as a ratio).
template <bool kUseEigen>
void BM_SpdSolve(benchmark::State& state) {
  const BipedModel model(RabbitParams());
  const StatePool pool;
  std::vector<Mat5> matrices;
  for (const Vec5& q : pool.q) matrices.push_back(model.MassMatrix(q, true));
  const Vec5 b = Vec5::Ones();
  std::size_t i = 0;
  for (auto _ : state) {
    Vec5 x;
    if constexpr (kUseEigen) {
      x = matrices[i & 255].llt().solve(b);
    } else {
      internal::SolveSpd<5>(matrices[i & 255], b, &x);
    }
    benchmark::DoNotOptimize(x);
    ++i;
  }
}

void BM_ImpactMap(benchmark::State& state) {
  const BipedModel model(RabbitParams());
  BipedState pre;
  pre.q = testing::TextbookImpactConfiguration();
  pre.qd << -1.3, 0, 0, 0, 0;
  for (auto _ : state) {
    const ImpactResult r = ApplyImpact(model, pre);
    benchmark::DoNotOptimize(r);
  }
}

// One controlled forward step of single support ending in a located heel strike and
// impact. Argument: integrator tolerance 10^-arg (rel = abs); 0 = the simulator's default.
// The "realtime_factor" counter is simulated seconds per wall-clock second.
void BM_SimulateOneStep(benchmark::State& state) {
  const BipedModel model(RabbitParams());
  const BipedState x0 = testing::TextbookPostImpactState(model);
  SimulatorConfig config;
  if (state.range(0) > 0) {
    config.rel_tol = config.abs_tol = std::pow(10.0, -static_cast<double>(state.range(0)));
  }
  config.max_steps = 1;
  config.max_time = 3.0;
  double simulated = 0.0;
  long evaluations = 0;
  long steps = 0;
  for (auto _ : state) {
    JointPdController pd(testing::SteppingPdConfig());
    const SimulationResult r = Simulate(model, x0, &pd, config);
    if (r.status != SimulationResult::Status::kCompletedSteps) {
      state.SkipWithError("the benchmark step did not complete");
      break;
    }
    simulated += r.final_time;
    evaluations += r.rhs_evaluations;
    steps += r.integrator_steps;
  }
  state.counters["accepted_steps"] =
      benchmark::Counter(static_cast<double>(steps) / static_cast<double>(state.iterations()));
  state.counters["realtime_factor"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  state.counters["rhs_evals_per_step"] = benchmark::Counter(
      static_cast<double>(evaluations) / static_cast<double>(state.iterations()));
}

BENCHMARK(BM_DynamicsTerms)
    ->Repetitions(30)
    ->ComputeStatistics("p99", Percentile99)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_ForwardDynamics)
    ->Repetitions(30)
    ->ComputeStatistics("p99", Percentile99)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_SpdSolve<true>)
    ->Name("BM_SpdSolve_EigenLlt")
    ->Repetitions(30)
    ->ComputeStatistics("p99", Percentile99)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_SpdSolve<false>)
    ->Name("BM_SpdSolve_Unrolled")
    ->Repetitions(30)
    ->ComputeStatistics("p99", Percentile99)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_ImpactMap)
    ->Repetitions(30)
    ->ComputeStatistics("p99", Percentile99)
    ->ReportAggregatesOnly(true);
BENCHMARK(BM_SimulateOneStep)
    ->Arg(0)
    ->Arg(8)
    ->Arg(9)
    ->Arg(10)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(30)
    ->ComputeStatistics("p99", Percentile99)
    ->ReportAggregatesOnly(true);

}  // namespace
}  // namespace triprtd::biped
