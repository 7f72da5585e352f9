#pragma once
/// What every TRIP-RTD service shares: its command-line options, a participant made from the
/// project's XML profiles (never Fast DDS's default), a Health publisher, SIGINT/SIGTERM as a
/// stop request, and the offline bundle (model, fits, target sets, gaits). Services stay thin:
/// they convert wire types at the edge (wire.h) and call the libraries.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <CLI/CLI.hpp>

#include "triprtd/common/result.h"
#include "triprtd/config/offline_config.h"
#include "triprtd/gait/gait.h"
#include "triprtd/online/planning_context.h"
#include "triprtd/transport/health_publisher.h"
#include "triprtd/transport/participant.h"
#include "triprtd/transport/stop_signal.h"

namespace triprtd::services {

struct ServiceOptions {
  std::string profiles;                     ///< XML profile files, comma-free; empty = the default
  std::vector<std::string> extra_profiles;  ///< loaded after `profiles` (site files)
  std::string profile = transport::kLoopbackUdpProfile;
  std::uint32_t domain = 0;
  std::string bundle = online::kDefaultBundleDir;
  std::string config = "deploy/config/offline.yaml";
  std::string instance;            ///< Health instance name; default: the service's name
  std::string log_level = "info";  ///< spdlog level: trace, debug, info, warn, error, off
};

/// Adds --profiles, --extra-profiles, --profile, --domain, --instance, --log-level and, if
/// `bundle_options` (services that load the bundle), --bundle and --config.
void AddServiceOptions(CLI::App& app, ServiceOptions* options, bool bundle_options = true);

/// A running service's DDS side. Destroy in reverse order of creation (members are).
/// A service's main() body with every exception that escapes it turned into one line on
/// stderr and exit status 1 (no std::terminate, so the launcher sees a status, not a core).
template <typename Body>
int Guarded(const char* name, Body&& body) noexcept {
  try {
    return body();
  } catch (const std::exception& error) {
    std::fprintf(stderr, "%s: %s\n", name, error.what());
  } catch (...) {
    std::fprintf(stderr, "%s: an exception that is not a std::exception\n", name);
  }
  return 1;
}

/// Every member is set when StartService succeeds (pointers, not optionals: there is no
/// half-started runtime to test for).
struct ServiceRuntime {
  std::unique_ptr<transport::ParticipantFactory> factory;  ///< the profiles, for more participants
  std::unique_ptr<transport::StopSignal> stop;
  std::unique_ptr<transport::Participant> participant;
  std::unique_ptr<transport::HealthPublisher> health;
};

/// Sets the spdlog level, installs the stop signal, loads the profiles, creates the
/// participant and the Health publisher for `service`. Errors name the file, profile or domain.
Result<ServiceRuntime> StartService(const ServiceOptions& options, const std::string& service);

/// The offline bundle as services need it.
struct Bundle {
  config::OfflineConfig config;
  std::unique_ptr<online::PlanningContext> planning;  ///< model, fits, target sets, reach
  std::vector<gait::Gait> gaits;                      ///< indexed by fit.gait_index
  const gait::Gait& GaitOf(int step) const;
};
/// Loads and verifies the config and the bundle (errors name the file). `subintervals` is the
/// uniform K̄ grid of the reach table when the bundle has no reach.json. The planning
/// context's step safety gets `knee_limits` and the config scenario's obstacle.
Result<Bundle> LoadBundle(const ServiceOptions& options, int subintervals = 10,
                          const tracking::KneeEnvelope& knee_limits = {});

/// --q-min, --q-max, --rate-max, --torque-max: the prosthetic knee's envelope, one set of
/// flags for the knee tracker (which enforces it) and the planner workers (which certify
/// plans inside it). Returns the options, to tell whether any was given.
std::vector<CLI::Option*> AddKneeLimitOptions(CLI::App& app, tracking::KneeEnvelope* envelope);

/// Prints "triprtd_<service>: <message>" to stderr and returns exit code 2 (refuse to start).
int Refuse(const std::string& service, const std::string& message);

/// Parses argv with CLI11; returns an exit code when the program should stop now (--help: 0,
/// bad arguments: 2, with a one-line reason), else nullopt.
std::optional<int> ParseArguments(CLI::App& app, int argc, char** argv, const std::string& service);

/// `text` cut to at most `max_bytes` bytes without splitting a UTF-8 sequence (IDL string<N>
/// is N bytes; fastddsgen's fixed_string would cut anywhere).
std::string TruncateUtf8(std::string_view text, std::size_t max_bytes);

/// Seconds on the steady clock, the `now_s` the online cores take.
double SteadySeconds();

/// Rate limit for log lines in a service loop: Allow() is true for at most `burst` calls per
/// `window`; TakeSuppressed() counts the others (for "… N more").
class LogLimiter {
 public:
  explicit LogLimiter(int burst = 10,
                      std::chrono::steady_clock::duration window = std::chrono::seconds(1))
      : burst_(burst), window_(window) {}
  bool Allow();
  /// Calls refused since the previous TakeSuppressed(), and resets the count.
  std::uint64_t TakeSuppressed();

 private:
  int burst_;
  std::chrono::steady_clock::duration window_;
  std::chrono::steady_clock::time_point window_start_{};
  int in_window_ = 0;
  std::uint64_t suppressed_ = 0;
};

}  // namespace triprtd::services
