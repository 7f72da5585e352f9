// triprtd_planner_worker: one planner_worker process as a DDS service (README.md). It hosts the
// planner workers of the K_p subintervals it owns (one with --worker-id, several with
// --kp-indices or --process/--processes), reads each round's StumbleEvent and HumanPrediction
// and writes one PlanResult per owned K_p.
#include <exception>
#include <string>
#include <vector>

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "planner_worker_service.h"
#include "round_inputs.h"
#include "service_support.h"
#include "triprtd/common/check.h"

namespace {

struct OwnershipFlags {
  int worker_id = -1, process = -1, processes = 0, subintervals = 10;
  std::vector<int> kp_indices;
};

triprtd::Result<triprtd::online::KpOwnership> Resolve(const OwnershipFlags& f) {
  using triprtd::online::KpOwnership;
  const int given = (f.worker_id >= 0) + !f.kp_indices.empty() + (f.processes > 0);
  if (given != 1) {
    return triprtd::Fail(
        "name the K_p this process owns with exactly one of --worker-id, --kp-indices or "
        "--process/--processes");
  }
  if (f.worker_id >= 0) return KpOwnership::Explicit({f.worker_id}, f.subintervals, "--worker-id");
  if (!f.kp_indices.empty()) return KpOwnership::Explicit(f.kp_indices, f.subintervals);
  if (f.process < 0) return triprtd::Fail("--processes: needs --process");
  return KpOwnership::Interleaved(f.process, f.processes, f.subintervals);
}

std::string InstanceName(const triprtd::online::KpOwnership& o) {
  std::string name = o.indices.size() == 1 ? "worker" : "workers";
  for (const int k : o.indices) name += "_" + std::to_string(k);
  return name;
}

int Run(int argc, char** argv) {
  using namespace triprtd;
  const std::string name = "planner_worker";
  CLI::App app{
      "TRIP-RTD planner worker process: plans each round (StumbleEvent + HumanPrediction) on the "
      "K_p subintervals it owns, one solve at a time"};
  services::ServiceOptions options;
  services::AddServiceOptions(app, &options);
  services::PlannerWorkerService::Settings settings;
  OwnershipFlags own;
  services::RoundOptions round;
  app.add_option("--worker-id", own.worker_id, "Own the one subinterval I: K_p = [I/N, (I+1)/N]")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--kp-indices", own.kp_indices,
                 "Own these subintervals (e.g. --kp-indices 0 5), planned in index order")
      ->delimiter(',');
  app.add_option("--process", own.process, "With --processes P: this process's index p")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--processes", own.processes,
                 "Interleaved ownership: process p of P owns every K_p index k = p (mod P)")
      ->check(CLI::Range(1, 1000));
  app.add_option("--subintervals", own.subintervals, "Number N of K_p subintervals (= workers)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  app.add_option("--threads", settings.threads,
                 "Threads an exact-path round is split over (K_p j on thread j mod T); Ipopt "
                 "rounds always run on one (Ipopt with MUMPS is not thread-safe)")
      ->capture_default_str()
      ->check(CLI::Range(1, 64));
  services::AddRoundOptions(app, &round, /*with_cost=*/true);
  tracking::KneeEnvelope knee_limits;  // the knee tracker's flags: plans certified inside them
  services::AddKneeLimitOptions(app, &knee_limits);
  app.add_flag(
      "--messaging-only", settings.messaging_only,
      "Benchmark only: answer every round at once with PLAN_DEADLINE, planning nothing (the "
      "deployment's messaging floor, deploy/system/latency_floor.yaml); the arbiter falls back "
      "every round");
  if (std::optional<int> rc = services::ParseArguments(app, argc, argv, name)) return *rc;
  Result<online::KpOwnership> ownership = Resolve(own);
  if (!ownership) return services::Refuse(name, ownership.error().message);
  settings.ownership = *ownership;
  if (options.instance.empty()) options.instance = InstanceName(settings.ownership);
  try {
    try {
      knee_limits.Validate();
    } catch (const ContractViolation& e) {
      return services::Refuse(name, std::string("knee envelope: ") + e.what());
    }
    Result<services::Bundle> bundle = services::LoadBundle(options, own.subintervals, knee_limits);
    if (!bundle) return services::Refuse(name, bundle.error().message);
    settings.round = round.Resolve(bundle->planning->safety().DefaultRequest());
    Result<services::ServiceRuntime> rt = services::StartService(options, name);
    if (!rt) return services::Refuse(name, rt.error().message);
    auto service = services::PlannerWorkerService::Create(*bundle->planning, *rt->participant,
                                                          rt->health.get(), settings);
    if (!service) return services::Refuse(name, service.error().message);
    spdlog::info("planner_worker: domain {}, profile {}, bundle {} ({} step lengths, reach {})",
                 options.domain, options.profile, options.bundle, bundle->planning->step_lengths(),
                 bundle->planning->reach_from_bundle() ? "from reach.json" : "built from the fits");
    if (settings.messaging_only) {
      spdlog::warn(
          "planner_worker: --messaging-only: every round is answered PLAN_DEADLINE without "
          "planning");
    }
    (*service)->Run(*rt->stop);
  } catch (const std::exception& error) {
    // Expected failures are values above; an exception here is a bug, not a refusal.
    spdlog::critical("planner_worker: {}", error.what());
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return triprtd::services::Guarded("triprtd_planner_worker", [&] { return Run(argc, argv); });
}
