// triprtd_command_delay_bridge: the knee tracker of tests/system/command_delay_test.sh runs on
// a second DDS domain that only this bridge joins. SensorState goes to it and KneeTorque comes
// back at once; every KneeCommand is held back --delay-ms first. The simulator therefore has
// each round's command long before the tracker does — the race the lockstep must not lose
// (a deterministic tick waits; a real-time trial records the ticks the plan was not applied).
// Health says OK once its readers on both sides have their writers and the tracker serves.
#include <chrono>
#include <cstdio>
#include <deque>
#include <string>
#include <utility>

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "readiness.h"
#include "service_support.h"
#include "triprtd/transport/endpoint.h"

namespace {

using namespace triprtd;
using Clock = std::chrono::steady_clock;

template <typename T>
const Error* ErrorOf(const Result<T>& r) {
  return r ? nullptr : &r.error();
}

int Run(services::ServiceRuntime& rt, transport::Participant& tracker_side,
        std::chrono::milliseconds delay) {
  auto commands_in = transport::Reader<KneeCommand>::Create(*rt.participant);
  auto states_in = transport::Reader<SensorState>::Create(*rt.participant);
  auto torques_out = transport::Writer<KneeTorque>::Create(*rt.participant);
  auto commands_out = transport::Writer<KneeCommand>::Create(tracker_side);
  auto states_out = transport::Writer<SensorState>::Create(tracker_side);
  auto torques_in = transport::Reader<KneeTorque>::Create(tracker_side);
  for (const Error* e : {ErrorOf(commands_in), ErrorOf(states_in), ErrorOf(torques_out),
                         ErrorOf(commands_out), ErrorOf(states_out), ErrorOf(torques_in)}) {
    if (e != nullptr) return services::Refuse("command_delay_bridge", e->message);
  }
  services::InputGate gate("command_delay_bridge",
                           {{"KneeCommand", [&] { return commands_in->matched(); }},
                            {"SensorState", [&] { return states_in->matched(); }},
                            {"KneeTorque (tracker side)", [&] { return torques_in->matched(); }}},
                           services::kInputWait, "relaying");
  std::deque<std::pair<Clock::time_point, KneeCommand>> held;
  long commands = 0, states = 0, torques = 0;
  while (!rt.stop->stop_requested()) {
    if (gate.Opens()) {
      // The tracker's Health is on its own domain, out of the simulator's sight: this bridge's
      // OK stands for it. Nothing flows before the simulator has seen that OK.
      Result<void> ready = services::WaitForHealthy(tracker_side, {{"knee_tracker", 1}},
                                                    std::chrono::seconds(30), rt.stop.get());
      if (!ready)
        return services::Refuse("command_delay_bridge", "tracker " + ready.error().message);
      services::AnnounceReady(rt.health.get(), "relaying, KneeCommand held back " +
                                                   std::to_string(delay.count()) + " ms");
    }
    states_in->WaitFor(std::chrono::milliseconds(1));
    for (const SensorState& s : states_in->Take()) (void)states_out->Write(s), ++states;
    for (const KneeTorque& k : torques_in->Take()) (void)torques_out->Write(k), ++torques;
    for (const KneeCommand& c : commands_in->Take()) held.emplace_back(Clock::now() + delay, c);
    while (!held.empty() && held.front().first <= Clock::now()) {
      (void)commands_out->Write(held.front().second);
      held.pop_front();
      ++commands;
    }
  }
  std::printf(
      "command_delay_bridge: %ld KneeCommands held back %lld ms, %ld SensorStates, %ld KneeTorques "
      "relayed\n",
      commands, static_cast<long long>(delay.count()), states, torques);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "TRIP-RTD test bridge: the knee tracker on a second domain, its KneeCommands held back "
      "(tests/system/command_delay_test.sh)"};
  services::ServiceOptions options;
  services::AddServiceOptions(app, &options, false);
  int delay_ms = 500, offset = 1;
  app.add_option("--delay-ms", delay_ms, "Hold every KneeCommand back this long [ms]")
      ->capture_default_str()
      ->check(CLI::Range(0, 10000));
  app.add_option("--tracker-domain-offset", offset, "The tracker's domain = --domain + this")
      ->capture_default_str()
      ->check(CLI::Range(1, 100));
  if (std::optional<int> rc = services::ParseArguments(app, argc, argv, "command_delay_bridge"))
    return *rc;
  auto rt = services::StartService(options, "command_delay_bridge");
  if (!rt) return services::Refuse("command_delay_bridge", rt.error().message);
  auto tracker_side =
      rt->factory->Create(options.profile, options.domain + static_cast<std::uint32_t>(offset));
  if (!tracker_side) return services::Refuse("command_delay_bridge", tracker_side.error().message);
  return Run(*rt, *tracker_side, std::chrono::milliseconds(delay_ms));
}
