#pragma once
/// Publishes a service's Health (DESIGN.md §5): a heartbeat every `period`, and at once on a
/// state change or an error. QoS profile `health` (reliable, transient local, keep last 1 per
/// (service, instance)), so a monitor that starts late sees every service's latest sample.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "triprtd/common/result.h"
#include "triprtd/transport/endpoint.h"
#include "triprtd/transport/participant.h"

namespace triprtd::transport {

struct HealthOptions {
  std::string service;                     ///< e.g. "planner_worker" (≤ 64 bytes, the IDL bound)
  std::string instance;                    ///< e.g. "worker_3" (≤ 64 bytes)
  std::chrono::milliseconds period{1000};  ///< heartbeat period [ms], > 0
  EndpointOptions endpoint;                ///< defaults: topic "Health", profile "health"
};

class HealthPublisher {
 public:
  /// Publishes HEALTH_STARTING at once, then heartbeats from a background thread.
  static Result<std::unique_ptr<HealthPublisher>> Create(const Participant& participant,
                                                         HealthOptions options);
  /// Publishes HEALTH_STOPPING and stops the heartbeat.
  ~HealthPublisher();
  HealthPublisher(const HealthPublisher&) = delete;
  HealthPublisher& operator=(const HealthPublisher&) = delete;

  /// Sets the state and message and publishes at once.
  void SetState(HealthState state, const std::string& message);
  /// Counts an error, sets the message, publishes at once; the state is left to the caller
  /// (one failed callback need not make a service DEGRADED).
  void ReportError(const std::string& message);

  /// The last sample published.
  Health last() const;
  /// Heartbeats or updates that could not be written (they are retried by the next one).
  std::uint64_t write_failures() const;
  const Writer<Health>& writer() const { return writer_; }

 private:
  HealthPublisher(Writer<Health> writer, HealthOptions options);
  void PublishLocked();  // requires mutex_
  void Run();

  Writer<Health> writer_;
  HealthOptions options_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  Health current_;
  std::uint64_t write_failures_ = 0;
  std::thread thread_;
};

}  // namespace triprtd::transport
