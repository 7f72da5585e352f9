#pragma once
/// Waiting on several readers at once with a DDS WaitSet (the DATA_AVAILABLE status condition
/// of each): a service whose next input may come on any of its topics wakes for the first one,
/// instead of sleeping on one reader while another's sample waits.

#include <chrono>
#include <memory>
#include <vector>

#include "triprtd/transport/endpoint.h"

namespace triprtd::transport {

class DataWait {
 public:
  /// The readers must outlive this (a service declares it after them).
  template <typename... T>
  explicit DataWait(const Reader<T>&... readers) : DataWait(std::vector{readers.get()...}) {}
  explicit DataWait(const std::vector<eprosima::fastdds::dds::DataReader*>& readers);
  ~DataWait();
  DataWait(DataWait&&) noexcept;
  DataWait& operator=(DataWait&&) noexcept;
  DataWait(const DataWait&) = delete;
  DataWait& operator=(const DataWait&) = delete;

  /// True at once if a reader holds an unread sample, else when one arrives; false on timeout.
  bool Wait(std::chrono::nanoseconds timeout);

  struct State;

 private:
  std::unique_ptr<State> state_;
};

}  // namespace triprtd::transport
