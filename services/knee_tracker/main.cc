// triprtd_knee_tracker: the prosthetic knee's tracking controller as a DDS service
// (README.md). Lockstep with the simulator: one KneeTorque per SensorState tick.
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "knee_tracker_service.h"
#include "service_support.h"
#include "triprtd/common/check.h"

namespace {

int Run(int argc, char** argv) {
  using namespace triprtd;
  CLI::App app{
      "TRIP-RTD knee tracker: tracks the commanded stance-knee trajectory (eq. 8) inside a safety "
      "envelope"};
  services::ServiceOptions options;
  services::AddServiceOptions(app, &options);
  int command_wait_ms = 200;
  app.add_option("--command-wait-ms", command_wait_ms,
                 "How long the first tick of a request waits for its KneeCommand before the "
                 "nominal knee [ms] "
                 "(once per request; its later ticks do not wait)")
      ->capture_default_str()
      ->check(CLI::Range(0, 10000));
  // The actuator's limits: a site sets its own prosthesis's (defaults: tracking::KneeEnvelope);
  // the planner workers take the same flags.
  tracking::KneeEnvelope envelope;
  const std::vector<CLI::Option*> limits = services::AddKneeLimitOptions(app, &envelope);
  if (std::optional<int> rc = services::ParseArguments(app, argc, argv, "knee_tracker")) return *rc;
  std::optional<tracking::KneeEnvelope> override;  // only when a limit was given
  for (const CLI::Option* o : limits) {
    if (o->count() > 0) override = envelope;
  }
  try {
    envelope.Validate();
  } catch (const ContractViolation& e) {
    return services::Refuse("knee_tracker", std::string("safety envelope: ") + e.what());
  }
  Result<services::Bundle> bundle = services::LoadBundle(options);
  if (!bundle) return services::Refuse("knee_tracker", bundle.error().message);
  Result<services::ServiceRuntime> rt = services::StartService(options, "knee_tracker");
  if (!rt) return services::Refuse("knee_tracker", rt.error().message);
  auto service =
      services::KneeTrackerService::Create(*bundle, *rt->participant, rt->health.get(),
                                           {std::chrono::milliseconds(command_wait_ms), override});
  if (!service) return services::Refuse("knee_tracker", service.error().message);
  spdlog::info("knee_tracker: domain {}, profile {}, {} step lengths", options.domain,
               options.profile, bundle->planning->step_lengths());
  (*service)->Run(*rt->stop);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return triprtd::services::Guarded("triprtd_knee_tracker", [&] { return Run(argc, argv); });
}
