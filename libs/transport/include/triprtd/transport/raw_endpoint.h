#pragma once
/// Serialized payloads, untouched, on the project's topics: what the recorder reads and replay
/// writes (DESIGN.md §6). A raw endpoint registers the topic's own type name, so it matches the
/// services' typed endpoints, but hands out and takes the CDR bytes verbatim (4-byte
/// encapsulation header included) instead of decoding them. Keys of keyed topics are computed
/// by fastddsgen's type from the bytes, so instances are the same as the original writer's.
///
/// A participant may hold either raw or typed endpoints for one type name, not both (Fast DDS
/// registers one TopicDataType per name per participant).

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "triprtd/common/result.h"
#include "triprtd/transport/participant.h"

namespace triprtd::transport {

/// One of the online system's topics (topics.h), with what the recorder and replay need.
struct TopicInfo {
  std::string_view topic;
  std::string_view type_name;       ///< fully qualified, "triprtd::SensorState"
  std::string_view qos_profile;     ///< the services' endpoint profile
  std::string_view record_profile;  ///< data_reader profile the recorder uses (keep all)
  std::string_view replay_profile;  ///< data_writer profile replay uses (keep all, blocking)
  bool keyed = false;  ///< the type has @key members: DDS orders samples only per instance
};

/// Every topic of topics.h, in a fixed order.
std::span<const TopicInfo> KnownTopics();
/// The entry for `topic`, or nullptr.
const TopicInfo* FindTopic(std::string_view topic);

/// A serialized sample as it crossed the wire.
struct RawSample {
  std::vector<std::uint8_t> payload;        ///< CDR, encapsulation header first
  std::int64_t source_timestamp_ns = 0;     ///< the writer's timestamp (Unix time)
  std::int64_t reception_timestamp_ns = 0;  ///< when this reader received it (Unix time)
};

/// Publishes recorded payloads on a known topic.
class RawWriter {
 public:
  /// `qos_profile` empty: the topic's replay_profile. Fails naming the topic if it is unknown.
  static Result<RawWriter> Create(const Participant& participant, std::string_view topic,
                                  std::string qos_profile = {});
  RawWriter(RawWriter&&) noexcept;
  RawWriter& operator=(RawWriter&&) noexcept;
  ~RawWriter();

  /// Publishes the bytes as they are. Fails for a payload shorter than the encapsulation header
  /// or longer than the type's largest serialized size.
  Result<void> Write(std::span<const std::uint8_t> payload);
  int matched() const;
  bool WaitForMatched(int n, std::chrono::nanoseconds timeout) const;
  /// Waits until every matched reader has acknowledged what was written; false on timeout.
  bool WaitForAcknowledgments(std::chrono::nanoseconds timeout) const;
  const std::string& topic() const;

  struct State;

 private:
  explicit RawWriter(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

/// Receives the payloads of a known topic.
class RawReader {
 public:
  /// `qos_profile` empty: the topic's record_profile.
  static Result<RawReader> Create(const Participant& participant, std::string_view topic,
                                  std::string qos_profile = {});
  RawReader(RawReader&&) noexcept;
  RawReader& operator=(RawReader&&) noexcept;
  ~RawReader();

  /// The next received sample with data, oldest first; nullopt if none.
  std::optional<RawSample> TakeNext();
  /// Appends every received sample with data to `out`, in the order the reader hands them out
  /// (per instance, oldest first), taking them in one call; returns how many.
  std::size_t TakeAll(std::vector<RawSample>* out);
  bool WaitFor(std::chrono::nanoseconds timeout);
  int matched() const;
  bool WaitForMatched(int n, std::chrono::nanoseconds timeout) const;
  const std::string& topic() const;
  const TopicInfo& info() const;

  struct State;

 private:
  explicit RawReader(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace triprtd::transport
