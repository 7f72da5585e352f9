#pragma once
/// Typed DataWriter/DataReader over fastddsgen's TopicDataTypes. Each endpoint gets its QoS
/// from a named XML profile (create_datawriter_with_profile), never from code; topic name
/// and profile default to TopicTraits<T>.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "triprtd/common/result.h"
#include "triprtd/transport/participant.h"
#include "triprtd/transport/topic_type.h"  // decoding that never throws
#include "triprtd/transport/topics.h"      // the PubSubTypes, hence a complete TopicDataType

namespace eprosima::fastdds::dds {
class DataReader;
class DataWriter;
}  // namespace eprosima::fastdds::dds

namespace triprtd::transport {

/// Overrides of TopicTraits<T>; empty means the default.
struct EndpointOptions {
  std::string topic;
  std::string qos_profile;
};

namespace internal {

/// The type-erased half of Writer<T>; see there.
class WriterCore {
 public:
  static Result<std::unique_ptr<WriterCore>> Create(
      const Participant& participant, std::unique_ptr<eprosima::fastdds::dds::TopicDataType> type,
      const std::string& topic, const std::string& qos_profile);
  ~WriterCore();
  WriterCore(const WriterCore&) = delete;
  WriterCore& operator=(const WriterCore&) = delete;

  Result<void> Write(const void* sample);
  /// Samples written successfully so far.
  std::uint64_t written() const;
  int matched() const;
  bool WaitForMatched(int n, std::chrono::nanoseconds timeout) const;
  bool WaitForAcknowledgments(std::chrono::nanoseconds timeout) const;
  const std::string& topic() const;
  eprosima::fastdds::dds::DataWriter* get() const;

  struct State;

 private:
  explicit WriterCore(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

/// The type-erased half of Reader<T>; see there.
class ReaderCore {
 public:
  static Result<std::unique_ptr<ReaderCore>> Create(
      const Participant& participant, std::unique_ptr<eprosima::fastdds::dds::TopicDataType> type,
      const std::string& topic, const std::string& qos_profile);
  ~ReaderCore();
  ReaderCore(const ReaderCore&) = delete;
  ReaderCore& operator=(const ReaderCore&) = delete;

  /// Takes the next sample with valid data into `sample` (skipping disposals); false if none.
  bool TakeNext(void* sample);
  /// Samples with data taken so far.
  std::uint64_t taken() const;
  bool WaitForData(std::chrono::nanoseconds timeout);
  int matched() const;
  bool WaitForMatched(int n, std::chrono::nanoseconds timeout) const;
  const std::string& topic() const;
  eprosima::fastdds::dds::DataReader* get() const;

  struct State;

 private:
  explicit ReaderCore(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

inline std::string OrDefault(const std::string& value, std::string_view fallback) {
  return value.empty() ? std::string(fallback) : value;
}

}  // namespace internal

/// Publishes T on its topic. Keeps its participant alive.
template <typename T>
class Writer {
 public:
  using Traits = TopicTraits<T>;

  static Result<Writer> Create(const Participant& participant,
                               const EndpointOptions& options = {}) {
    auto core =
        internal::WriterCore::Create(participant, MakeCheckedType<typename Traits::PubSubType>(),
                                     internal::OrDefault(options.topic, Traits::kTopic),
                                     internal::OrDefault(options.qos_profile, Traits::kQosProfile));
    if (!core) return std::unexpected(core.error());
    return Writer(std::move(*core));
  }

  /// Publishes one sample. Refuses (as an error) a sample with a sequence longer than its IDL
  /// bound, which fastddsgen 2.3.0 would send unchecked (see BoundsViolation).
  Result<void> Write(const T& sample) {
    if (const std::string violation = BoundsViolation(sample); !violation.empty()) {
      return Fail("DDS topic '" + core_->topic() +
                  "': sample exceeds the IDL bounds: " + violation);
    }
    return core_->Write(&sample);
  }
  /// Samples published so far (for counting sent against received or recorded).
  std::uint64_t written() const { return core_->written(); }
  /// Matched DataReaders right now.
  int matched() const { return core_->matched(); }
  /// Waits until at least `n` DataReaders are matched; false on timeout.
  bool WaitForMatched(int n, std::chrono::nanoseconds timeout) const {
    return core_->WaitForMatched(n, timeout);
  }
  /// True once every matched reliable reader has acknowledged every sample written, within
  /// `timeout` (before a writer goes: a deleted writer resends nothing).
  bool WaitForAcknowledgments(std::chrono::nanoseconds timeout) const {
    return core_->WaitForAcknowledgments(timeout);
  }
  const std::string& topic() const { return core_->topic(); }
  eprosima::fastdds::dds::DataWriter* get() const { return core_->get(); }

 private:
  explicit Writer(std::unique_ptr<internal::WriterCore> core) : core_(std::move(core)) {}
  std::unique_ptr<internal::WriterCore> core_;
};

/// Receives T from its topic. Keeps its participant alive.
template <typename T>
class Reader {
 public:
  using Traits = TopicTraits<T>;

  static Result<Reader> Create(const Participant& participant,
                               const EndpointOptions& options = {}) {
    auto core =
        internal::ReaderCore::Create(participant, MakeCheckedType<typename Traits::PubSubType>(),
                                     internal::OrDefault(options.topic, Traits::kTopic),
                                     internal::OrDefault(options.qos_profile, Traits::kQosProfile));
    if (!core) return std::unexpected(core.error());
    return Reader(std::move(*core));
  }

  /// Takes up to `max` received samples, oldest first (per instance); never blocks.
  std::vector<T> Take(std::size_t max = std::numeric_limits<std::size_t>::max()) {
    std::vector<T> out;
    T sample;
    while (out.size() < max && core_->TakeNext(&sample)) out.push_back(sample);
    return out;
  }
  /// Blocks until an unread sample is available; false on timeout.
  bool WaitFor(std::chrono::nanoseconds timeout) { return core_->WaitForData(timeout); }
  /// Samples taken so far.
  std::uint64_t taken() const { return core_->taken(); }
  /// Matched DataWriters right now.
  int matched() const { return core_->matched(); }
  /// Waits until at least `n` DataWriters are matched; false on timeout.
  bool WaitForMatched(int n, std::chrono::nanoseconds timeout) const {
    return core_->WaitForMatched(n, timeout);
  }
  const std::string& topic() const { return core_->topic(); }
  eprosima::fastdds::dds::DataReader* get() const { return core_->get(); }

 private:
  explicit Reader(std::unique_ptr<internal::ReaderCore> core) : core_(std::move(core)) {}
  std::unique_ptr<internal::ReaderCore> core_;
};

}  // namespace triprtd::transport
