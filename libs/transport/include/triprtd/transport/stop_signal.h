#pragma once
/// SIGINT/SIGTERM as a stop request a service can poll or wait on, so `main` leaves its loop
/// and the RAII handles delete the participants (a killed participant leaves /dev/shm
/// segments behind, DESIGN.md §5).

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <thread>

#include "triprtd/common/result.h"

namespace triprtd::transport {

/// Installs handlers for SIGINT and SIGTERM for its lifetime; at most one per process. The
/// handler only writes a byte to a pipe (async-signal-safe); a watcher thread turns it into
/// the stop flag and wakes the waiters, whichever thread the signal hit.
class StopSignal {
 public:
  /// Fails if another StopSignal is alive or the handlers cannot be installed.
  static Result<std::unique_ptr<StopSignal>> Install();
  /// Restores the previous handlers.
  ~StopSignal();
  StopSignal(const StopSignal&) = delete;
  StopSignal& operator=(const StopSignal&) = delete;

  bool stop_requested() const { return stop_.load(); }
  /// The signal that requested the stop (0: none, or RequestStop()).
  int signal_number() const { return signal_.load(); }
  /// Blocks until a stop is requested or `timeout` passes; true if stop was requested.
  bool WaitFor(std::chrono::nanoseconds timeout);
  /// Blocks until a stop is requested.
  void Wait();
  /// Requests the stop from code (e.g. a fatal error in a callback).
  void RequestStop();

 private:
  StopSignal() = default;
  void Watch();
  void Set(int signal_number);

  std::atomic<bool> stop_{false};
  std::atomic<int> signal_{0};
  std::mutex mutex_;
  std::condition_variable stopped_;
  std::thread watcher_;
};

}  // namespace triprtd::transport
