// triprtd_arbiter: the planning round as a DDS service (README.md). StumbleEvent and
// HumanPrediction in (the workers read them too), the N workers' PlanResults in, KneeCommand out.
#include <exception>
#include <map>
#include <string>

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "arbiter_service.h"
#include "round_inputs.h"
#include "service_support.h"

namespace {

int Run(int argc, char** argv) {
  using namespace triprtd;
  const std::string name = "arbiter";
  CLI::App app{
      "TRIP-RTD arbiter: opens a round per stumble, picks k_p* from the workers' results by the "
      "deadline or falls back"};
  services::ServiceOptions options;
  services::AddServiceOptions(app, &options, /*bundle_options=*/false);
  services::ArbiterService::Settings settings;
  double pending_timeout_s = settings.pending_timeout_s;
  services::RoundOptions round;
  app.add_option("--workers", settings.workers, "Number N of planner workers (= K_p subintervals)")
      ->capture_default_str()
      ->check(CLI::Range(1, 32));
  app.add_option("--worker-processes", settings.worker_processes,
                 "planner_worker processes hosting the N workers (waited for at start; 0: N)")
      ->capture_default_str()
      ->check(CLI::Range(0, 32));
  services::AddRoundOptions(app, &round, /*with_cost=*/false);
  app.add_option("--pending-timeout-s", pending_timeout_s,
                 "Clean-up: a HumanPrediction without its StumbleEvent is dropped after this "
                 "long (an event without its prediction falls back at the deadline) [s]")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  int startup_wait_ms = 10000;
  app.add_option("--startup-wait-ms", startup_wait_ms,
                 "At start, wait this long for every worker to be matched before serving [ms]")
      ->capture_default_str()
      ->check(CLI::Range(0, 600000));
  if (std::optional<int> rc = services::ParseArguments(app, argc, argv, name)) return *rc;
  settings.round = round.Resolve();
  settings.pending_timeout_s = pending_timeout_s;
  settings.startup_wait = std::chrono::milliseconds(startup_wait_ms);
  try {
    Result<services::ServiceRuntime> rt = services::StartService(options, name);
    if (!rt) return services::Refuse(name, rt.error().message);
    auto service = services::ArbiterService::Create(*rt->participant, rt->health.get(), settings);
    if (!service) return services::Refuse(name, service.error().message);
    spdlog::info("arbiter: domain {}, profile {}", options.domain, options.profile);
    (*service)->Run(*rt->stop);
  } catch (const std::exception& error) {
    spdlog::critical("arbiter: {}", error.what());
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return triprtd::services::Guarded("triprtd_arbiter", [&] { return Run(argc, argv); });
}
