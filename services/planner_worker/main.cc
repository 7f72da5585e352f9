// triprtd_planner_worker: one planner worker as a DDS service (README.md). N processes of
// this binary, worker I owning K̄p = [I/N, (I+1)/N], answer the arbiter's PlanRequests.
#include <exception>
#include <string>

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "planner_worker_service.h"
#include "service_support.h"

namespace {

int Run(int argc, char** argv) {
  using namespace triprtd;
  const std::string name = "planner_worker";
  CLI::App app{
      "TRIP-RTD planner worker: answers PlanRequests on its K_p subinterval (one solve at a time)"};
  services::ServiceOptions options;
  services::AddServiceOptions(app, &options);
  services::PlannerWorkerService::Settings settings;
  app.add_option("--worker-id", settings.worker_id,
                 "This worker's index I; it owns K_p = [I/N, (I+1)/N]")
      ->required()
      ->check(CLI::NonNegativeNumber);
  app.add_option("--subintervals", settings.subintervals,
                 "Number N of K_p subintervals (= workers)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  app.add_flag(
      "--messaging-only", settings.messaging_only,
      "Benchmark only: answer every request at once with PLAN_DEADLINE, planning nothing (the "
      "deployment's messaging floor, deploy/system/latency_floor.yaml); the arbiter falls back "
      "every round");
  if (std::optional<int> rc = services::ParseArguments(app, argc, argv, name)) return *rc;
  if (settings.worker_id >= settings.subintervals) {
    return services::Refuse(name, "--worker-id " + std::to_string(settings.worker_id) +
                                      " is not in [0, " + std::to_string(settings.subintervals) +
                                      ") (--subintervals)");
  }
  if (options.instance.empty()) options.instance = "worker_" + std::to_string(settings.worker_id);
  try {
    Result<services::Bundle> bundle = services::LoadBundle(options, settings.subintervals);
    if (!bundle) return services::Refuse(name, bundle.error().message);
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
          "planner_worker: --messaging-only: every request is answered PLAN_DEADLINE without "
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
