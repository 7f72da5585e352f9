// triprtd_arbiter: the planning round as a DDS service (README.md). StumbleEvent and
// HumanPrediction in, PlanRequest to the N workers, PlanResults back, KneeCommand out.
#include <exception>
#include <map>
#include <string>

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "arbiter_service.h"
#include "service_support.h"

namespace {

int Run(int argc, char** argv) {
  using namespace triprtd;
  const std::string name = "arbiter";
  CLI::App app{
      "TRIP-RTD arbiter: one PlanRequest per stumble, picks k_p* from the workers' results or "
      "falls back"};
  services::ServiceOptions options;
  services::AddServiceOptions(app, &options, /*bundle_options=*/false);
  services::ArbiterService::Settings settings;
  double deadline_ms = 75.0;
  double pending_timeout_s = settings.pending_timeout_s;
  std::string solver = "exact";
  std::string cost = "zero";
  app.add_option("--workers", settings.workers, "Number N of planner workers (= K_p subintervals)")
      ->capture_default_str()
      ->check(CLI::Range(1, 32));
  app.add_option("--deadline-ms", deadline_ms,
                 "Results are accepted until this long after the PlanRequest is written; also the "
                 "solver budget [ms]")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  app.add_option("--solver", solver, "Solver the workers run")
      ->capture_default_str()
      ->check(CLI::IsMember({"exact", "ipopt"}));
  app.add_option("--cost", cost, "Cost phi(k_p) the workers minimise")
      ->capture_default_str()
      ->check(CLI::IsMember({"zero", "preferred", "knee_work"}));
  app.add_option("--preferred-kp", settings.request.preferred_kp,
                 "k_p the preferred cost pulls toward, in [0, 1]")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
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
  settings.request.deadline_s = 1e-3 * deadline_ms;
  settings.request.solver = solver == "ipopt" ? SOLVER_IPOPT : SOLVER_EXACT;
  settings.request.cost = cost == "preferred"   ? COST_PREFERRED
                          : cost == "knee_work" ? COST_KNEE_WORK
                                                : COST_ZERO;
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
