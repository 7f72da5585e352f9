#pragma once
/// What replay reads from recordings: the messages of one or more MCAP files, with their
/// topics, in log-time order, filtered by topic and start offset. No DDS here.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "triprtd/common/result.h"
#include "triprtd/mcap/mcap.h"

namespace triprtd::replay {

struct RecordedMessage {
  int topic = 0;  ///< index into RecordedMessages::topics
  std::uint64_t log_time_ns = 0;
  std::uint64_t publish_time_ns = 0;
  std::vector<std::uint8_t> payload;
};

struct RecordedTopic {
  std::string name;
  std::string type_name;  ///< the channel's schema name ("triprtd::SensorState")
  bool keyed = false;     ///< channel metadata dds_keyed: DDS orders it only per instance
};

struct RecordedMessages {
  std::vector<RecordedTopic> topics;
  std::vector<RecordedMessage> messages;  ///< by log time, ties in file order
  std::uint64_t first_log_time_ns = 0;    ///< of the recording, before the start offset
};

struct Selection {
  std::vector<std::string> topic_patterns;  ///< full-match regexes; empty: every topic
  double start_s = 0;                       ///< skip messages before first + start_s
  double duration_s = 0;  ///< > 0: only messages before first + start_s + duration_s
};

/// Reads every file (in the order given, as one recording). Fails naming the file for a file
/// that cannot be read or is corrupt, a channel whose encoding is not `cdr`, a pattern that is
/// not a regex, or a selection that leaves no messages.
Result<RecordedMessages> LoadRecordedMessages(const std::vector<std::filesystem::path>& files,
                                              const Selection& selection);

/// When message `m` is due, relative to the first selected message [s], at `rate` (> 0).
double DueSeconds(const RecordedMessages& recording, const RecordedMessage& m, double rate);

/// One topic of two recordings compared payload by payload.
struct TopicComparison {
  std::string topic;
  bool keyed = false;  ///< compared as a multiset (DDS orders a keyed topic per instance only)
  std::size_t messages_a = 0, messages_b = 0;
  bool equal = false;
  std::size_t first_difference = 0;  ///< unkeyed and not equal: index of the first mismatch
};

/// Per topic (every topic of either side, by name), whether the payloads are byte for byte
/// the same: in order for an unkeyed topic, as a multiset for a keyed one.
std::vector<TopicComparison> ComparePayloads(const RecordedMessages& a, const RecordedMessages& b);

}  // namespace triprtd::replay
