#pragma once
/// Pieces shared by the typed (endpoint.cc) and raw (raw_endpoint.cc) endpoints.

#include <chrono>
#include <condition_variable>
#include <mutex>

#include <fastdds/rtps/common/Time_t.h>

namespace triprtd::transport::internal {

// Matched-count bookkeeping shared by writers and readers: the Fast DDS listener thread sets
// the count, waiting threads block on the condition variable (no polling).
class MatchedCount {
 public:
  void Set(int count) {
    {
      std::lock_guard lock(mutex_);
      count_ = count;
    }
    changed_.notify_all();
  }
  int Get() const {
    std::lock_guard lock(mutex_);
    return count_;
  }
  bool WaitFor(int n, std::chrono::nanoseconds timeout) const {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return count_ >= n; });
  }

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  int count_ = 0;
};

inline eprosima::fastrtps::Duration_t ToDuration(std::chrono::nanoseconds d) {
  if (d.count() <= 0) return eprosima::fastrtps::Duration_t(0, 0);
  const auto seconds = std::chrono::duration_cast<std::chrono::seconds>(d);
  return eprosima::fastrtps::Duration_t(static_cast<int32_t>(seconds.count()),
                                        static_cast<uint32_t>((d - seconds).count()));
}

}  // namespace triprtd::transport::internal
