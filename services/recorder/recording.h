#pragma once
/// One recording: MCAP files (libs/mcap) holding serialized DDS samples, split by size or
/// duration. No DDS here — the recorder service feeds it samples — so it is tested on its own.
///
/// Every file is self-describing: a Schema per type (`omgidl`, the type's self-contained IDL
/// text embedded at build time, idl/schema.h) and a Channel per topic (`cdr`, with the DDS type
/// name, whether it is keyed and the QoS profile as channel metadata), written before the topic's
/// first message in that file, and a Metadata record "triprtd" (software version, config hash,
/// bundle id, ...).

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "triprtd/common/result.h"
#include "triprtd/mcap/mcap.h"

namespace triprtd::services {

struct RecordingOptions {
  /// The file, or with splitting the pattern: out.mcap → out_000.mcap, out_001.mcap, ...
  std::filesystem::path out;
  std::uint64_t split_bytes = 0;  ///< start a new file past this size (0: never)
  double split_seconds = 0;       ///< ... or past this much log time (0: never)
  mcap::WriterOptions mcap;
  std::map<std::string, std::string> metadata;  ///< the "triprtd" Metadata record of every file
};

/// A topic as it is recorded.
struct RecordedTopic {
  std::string topic;
  std::string type_name;    ///< "triprtd::SensorState"
  std::string qos_profile;  ///< the services' profile, for the channel metadata
  bool keyed = false;       ///< the type has @key members (instances)
};

class Recording {
 public:
  /// Checks the options, creates the output directory if needed, and opens the first file. Fails
  /// naming the file or option.
  static Result<Recording> Open(RecordingOptions options);
  Recording(Recording&&) noexcept;
  Recording& operator=(Recording&&) noexcept;
  ~Recording();

  /// Appends one sample. A type without embedded schema text is a contract violation (throws):
  /// every recordable topic is one of idl/'s types.
  Result<void> Write(const RecordedTopic& topic, std::span<const std::uint8_t> payload,
                     std::uint64_t log_time_ns, std::uint64_t publish_time_ns);
  /// Closes the open file (renamed from .part to its name). Idempotent.
  Result<void> Close();

  /// Files finished so far (all of them after Close).
  const std::vector<std::filesystem::path>& files() const;
  /// Per topic, over all files: messages, payload bytes, first and last log time.
  struct TopicTotals {
    std::uint64_t messages = 0, bytes = 0, first_log_time_ns = 0, last_log_time_ns = 0;
  };
  const std::map<std::string, TopicTotals>& totals() const;
  /// Messages written per topic, over all files.
  std::map<std::string, std::uint64_t> counts() const;
  std::uint64_t bytes() const;  ///< payload bytes written
  /// From the first to the last message's log time [s] (0 with fewer than two messages).
  double log_span_s() const;

  struct State;

 private:
  explicit Recording(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

/// The name of split file `index` for `out`: out_000.mcap ...
std::filesystem::path SplitFileName(const std::filesystem::path& out, int index);

}  // namespace triprtd::services
