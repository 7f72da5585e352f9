// netns_ping: the smallest DDS participant the launcher and namespace tests need. A writer
// waits for a reader and writes KneeTorque samples; a reader waits for one and exits 0 when
// it arrives (1 on timeout, 2 on setup errors). It takes the services' common flags, so the
// launcher can start it like a service, and it can ignore SIGTERM to stand in for a service
// that must be SIGKILLed (whose /dev/shm segments the launcher then removes).
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "triprtd/transport/endpoint.h"
#include "triprtd/transport/participant.h"
#include "triprtd/transport/stop_signal.h"

namespace {

using namespace triprtd;
using Clock = std::chrono::steady_clock;

constexpr std::uint32_t kTrialId = 7;  // marks the samples as this program's

struct Options {
  std::string role = "writer";
  std::string profiles, profile = transport::kLoopbackUdpProfile, bundle, config, instance = "ping";
  std::vector<std::string> extra_profiles;
  std::uint32_t domain = 0;
  int timeout_ms = 20000;
  int hold_ms = 0;  // < 0: until SIGTERM/SIGINT (or forever with --ignore-sigterm)
  bool ignore_sigterm = false;
};

// Holds for hold_ms, calling `tick` every 100 ms (the writer keeps publishing meanwhile).
template <typename Tick>
void Hold(const Options& o, transport::StopSignal* stop, Tick tick) {
  const Clock::time_point end = Clock::now() + std::chrono::milliseconds(o.hold_ms);
  while (o.hold_ms < 0 || Clock::now() < end) {
    if (stop != nullptr && stop->WaitFor(std::chrono::milliseconds(100))) return;
    if (stop == nullptr) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    tick();
  }
}

int Run(const Options& o) {
  std::unique_ptr<transport::StopSignal> stop;
  if (o.ignore_sigterm) {
    std::signal(SIGTERM, SIG_IGN);
  } else if (auto installed = transport::StopSignal::Install()) {
    stop = std::move(*installed);
  }
  std::vector<std::filesystem::path> files{o.profiles.empty() ? transport::DefaultProfilesFile()
                                                              : std::filesystem::path(o.profiles)};
  for (const std::string& f : o.extra_profiles) files.emplace_back(f);
  auto factory = transport::ParticipantFactory::Load(files);
  if (!factory) return std::fprintf(stderr, "netns_ping: %s\n", factory.error().message.c_str()), 2;
  auto participant = factory->Create(o.profile, o.domain);
  if (!participant)
    return std::fprintf(stderr, "netns_ping: %s\n", participant.error().message.c_str()), 2;
  const auto timeout = std::chrono::milliseconds(o.timeout_ms);  // match or first sample
  if (o.role == "writer") {
    auto writer = transport::Writer<KneeTorque>::Create(*participant);
    if (!writer) return std::fprintf(stderr, "netns_ping: %s\n", writer.error().message.c_str()), 2;
    // In slices, so a stop request while waiting is honoured at once (a clean stop: exit 0).
    const Clock::time_point end = Clock::now() + timeout;
    while (!writer->WaitForMatched(1, std::chrono::milliseconds(100))) {
      if (stop != nullptr && stop->stop_requested()) return 0;
      if (Clock::now() >= end) {
        std::fprintf(stderr, "netns_ping %s: no reader matched within %d ms\n", o.instance.c_str(),
                     o.timeout_ms);
        return 1;
      }
    }
    KneeTorque sample;
    sample.trial_id(kTrialId);
    sample.torque_nm(1.5);
    std::uint64_t tick = 42;
    auto write = [&] {
      sample.tick(tick++);
      if (!writer->Write(sample)) std::fprintf(stderr, "netns_ping: write failed\n");
    };
    write();
    std::printf("netns_ping %s: sent tick=42 (pid %d)\n", o.instance.c_str(),
                static_cast<int>(getpid()));
    std::fflush(stdout);
    Hold(o, stop.get(), write);
    return 0;
  }
  auto reader = transport::Reader<KneeTorque>::Create(*participant);
  if (!reader) return std::fprintf(stderr, "netns_ping: %s\n", reader.error().message.c_str()), 2;
  const Clock::time_point end = Clock::now() + timeout;
  while (Clock::now() < end) {
    if (stop != nullptr && stop->stop_requested()) return 1;
    if (!reader->WaitFor(std::chrono::milliseconds(100))) continue;
    for (const KneeTorque& s : reader->Take()) {
      if (s.trial_id() != kTrialId) continue;
      std::printf("netns_ping %s: received tick=%llu (pid %d)\n", o.instance.c_str(),
                  static_cast<unsigned long long>(s.tick()), static_cast<int>(getpid()));
      for (const transport::PeerInfo& peer : participant->peers()) {
        for (const std::string& locator : peer.metatraffic_unicast)
          std::printf("  peer locator %s\n", locator.c_str());
      }
      std::fflush(stdout);
      Hold(o, stop.get(), [] {});
      return 0;
    }
  }
  std::fprintf(stderr, "netns_ping %s: no sample within %d ms\n", o.instance.c_str(), o.timeout_ms);
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"DDS ping for the launcher and network-namespace tests (KneeTorque, one sample)"};
  Options o;
  app.add_option("--role", o.role, "writer or reader")->check(CLI::IsMember({"writer", "reader"}));
  app.add_option("--profiles", o.profiles, "Fast DDS XML profiles file");
  app.add_option("--extra-profiles", o.extra_profiles, "More XML files, loaded after --profiles");
  app.add_option("--profile", o.profile, "Participant profile")->capture_default_str();
  app.add_option("--domain", o.domain, "DDS domain id")
      ->check(CLI::Range(0u, transport::kMaxDomainId));
  app.add_option("--bundle", o.bundle, "Ignored (the services' common flag)");
  app.add_option("--config", o.config, "Ignored (the services' common flag)");
  app.add_option("--instance", o.instance, "Name in the output");
  app.add_option("--timeout-ms", o.timeout_ms, "Wait for a match / a sample [ms]")
      ->capture_default_str();
  app.add_option("--hold-ms", o.hold_ms, "Stay alive afterwards [ms]; < 0: until a signal")
      ->capture_default_str();
  app.add_flag("--ignore-sigterm", o.ignore_sigterm, "Ignore SIGTERM (only SIGKILL ends it)");
  CLI11_PARSE(app, argc, argv);
  return Run(o);
}
