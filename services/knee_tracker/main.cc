// triprtd_knee_tracker: the prosthetic knee's tracking controller as a DDS service
// (README.md). Lockstep with the simulator: one KneeTorque per SensorState tick.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include "knee_tracker_service.h"
#include "service_support.h"

int main(int argc, char** argv) {
  using namespace triprtd;
  CLI::App app{"TRIP-RTD knee tracker: tracks the commanded stance-knee trajectory (eq. 8) inside a safety envelope"};
  services::ServiceOptions options;
  services::AddServiceOptions(app, &options);
  int command_wait_ms = 200;
  app.add_option("--command-wait-ms", command_wait_ms,
                 "How long a tick waits for its request's KneeCommand before the nominal knee [ms]")
      ->capture_default_str()->check(CLI::Range(0, 10000));
  if (std::optional<int> rc = services::ParseArguments(app, argc, argv, "knee_tracker")) return *rc;
  Result<services::Bundle> bundle = services::LoadBundle(options);
  if (!bundle) return services::Refuse("knee_tracker", bundle.error().message);
  Result<services::ServiceRuntime> rt = services::StartService(options, "knee_tracker");
  if (!rt) return services::Refuse("knee_tracker", rt.error().message);
  auto service = services::KneeTrackerService::Create(*bundle, *rt->participant, rt->health.get(),
                                                      {std::chrono::milliseconds(command_wait_ms)});
  if (!service) return services::Refuse("knee_tracker", service.error().message);
  spdlog::info("knee_tracker: domain {}, profile {}, {} step lengths", options.domain, options.profile,
               bundle->planning->step_lengths());
  (*service)->Run(*rt->stop);
  return 0;
}
