#pragma once
/// The deployment's readiness handshake over Health.
///
/// A reliable, volatile DDS reader drops DATA from a writer it has not matched yet, and does
/// not ask for it again once it has (Fast DDS 2.9; eProsima/Fast-DDS#2641, #3009). A writer
/// sees its own side of the match only, so "my writer matched your reader" does not mean the
/// first sample arrives. Each service therefore serves from the start but says HEALTH_OK only
/// once every input reader has matched a writer (InputGate); a driver waits for HEALTH_OK from
/// the services it talks to (WaitForHealthy) before its first sample.

#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include "triprtd/common/result.h"
#include "triprtd/transport/health_publisher.h"
#include "triprtd/transport/participant.h"
#include "triprtd/transport/stop_signal.h"

namespace triprtd::services {

/// How long a service waits for a writer of each input before it says HEALTH_OK anyway.
inline constexpr std::chrono::milliseconds kInputWait{10000};

/// Whether a service's input readers have each matched a writer yet. The service serves all
/// the while; only its HEALTH_OK waits for the gate.
class InputGate {
 public:
  struct Input {
    std::string topic;
    std::function<int()> matched_writers;
    int writers = 1;  ///< matched writers needed (e.g. one PlanResult writer per planner worker)
  };
  /// Opens when every input has a writer, or `wait` after construction, whichever is first.
  /// Logs "<service>: <serving>; Health says OK once … have a writer".
  InputGate(std::string service, std::vector<Input> inputs, std::chrono::milliseconds wait,
            const std::string& serving = "serving");

  /// True exactly once: at the first call at which the gate is open. If `wait` ran out, it
  /// logs a warning naming the inputs still without a writer.
  bool Opens();
  bool open() const { return open_; }

 private:
  std::string service_;
  std::vector<Input> inputs_;
  std::chrono::milliseconds wait_;
  std::chrono::steady_clock::time_point until_;
  bool open_ = false;
};

/// Health goes HEALTH_OK with `message`, unless an error was reported before: then its message
/// stays, so that a monitor still reads the first problem. Nothing without a publisher.
void AnnounceReady(transport::HealthPublisher* health, const std::string& message);

/// The Health instances a driver waits for: `count` instances of `service` in HEALTH_OK or
/// HEALTH_DEGRADED (both serve).
struct HealthyNeed {
  std::string service;
  int count = 1;
};

/// Parses "arbiter,human_prediction,planner_worker*10" (`*N`: N instances). Errors name the entry.
Result<std::vector<HealthyNeed>> ParseHealthyNeeds(const std::string& text);

/// Waits until Health shows every need met, or `timeout`, or a stop request. The error names
/// each service short of its count, with the states seen.
Result<void> WaitForHealthy(const transport::Participant& participant,
                            const std::vector<HealthyNeed>& needs,
                            std::chrono::milliseconds timeout,
                            const transport::StopSignal* stop = nullptr);

}  // namespace triprtd::services
