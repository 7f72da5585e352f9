#pragma once
/// Sample recordings for the MCAP tests and the conformance check: several schemas and
/// channels (one without a schema), seeded messages of varied sizes (empty, small, larger than
/// a chunk), equal and increasing log times, and metadata written between messages.

#include <cstdint>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "triprtd/common/result.h"
#include "triprtd/mcap/mcap.h"

namespace triprtd::mcap::testing {

/// What was written, in order: the oracle the reader is checked against.
struct WrittenSample {
  std::vector<Schema> schemas;    ///< by id
  std::vector<Channel> channels;  ///< by id
  std::vector<Message> messages;
  std::vector<Metadata> metadata;
  Statistics statistics;  ///< Writer::statistics() after Close
};

/// `disorder` > 0: each message's log time is moved back by up to that many ns, so messages
/// arrive out of log-time order, as a recorder's do (the writer puts each chunk in order).
inline Result<WrittenSample> WriteSample(const std::filesystem::path& path,
                                         const WriterOptions& options, int message_count,
                                         std::uint64_t seed, std::uint64_t disorder = 0) {
  WrittenSample out;
  auto writer = Writer::Open(path, options);
  if (!writer) return std::unexpected(writer.error());

  const struct {
    const char* name;
    const char* text;
  } kSchemas[] = {
      {"triprtd::SensorState", "module triprtd { struct SensorState { double q[7]; }; };"},
      {"triprtd::Health", "module triprtd { struct Health { string worker; long code; }; };"},
      {"triprtd::StumbleEvent", "module triprtd { struct StumbleEvent { double t; }; };"},
  };
  for (const auto& s : kSchemas) {
    auto id = writer->AddSchema(s.name, "omgidl", s.text);
    if (!id) return std::unexpected(id.error());
    out.schemas.push_back({*id, s.name, "omgidl", s.text});
  }
  const struct {
    std::uint16_t schema_id;
    const char* topic;
    const char* encoding;
    std::map<std::string, std::string> metadata;
  } kChannels[] = {
      {1, "rt/sensor_state", "cdr", {{"qos", "best_effort"}}},
      {2, "rt/health/planner", "cdr", {}},
      {2, "rt/health/tracker", "cdr", {{"worker", "tracker"}, {"rate_hz", "50"}}},
      {3, "rt/stumble_event", "cdr", {}},
      {0, "log/text", "json", {}},  // no schema
  };
  for (const auto& c : kChannels) {
    auto id = writer->AddChannel(c.schema_id, c.topic, c.encoding, c.metadata);
    if (!id) return std::unexpected(id.error());
    out.channels.push_back({*id, c.schema_id, c.topic, c.encoding, c.metadata});
  }

  const Metadata first{"experiment", {{"subject", "S07"}, {"site", "lab-2"}}};
  if (auto ok = writer->AddMetadata(first); !ok) return std::unexpected(ok.error());
  out.metadata.push_back(first);

  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> channel_dist(0, static_cast<int>(out.channels.size()) - 1);
  std::uniform_int_distribution<int> size_class(0, 99);
  std::uniform_int_distribution<int> byte_dist(0, 255);
  std::vector<std::uint32_t> sequence(out.channels.size(), 0);
  std::uint64_t t = 1'700'000'000'000'000'000ULL;
  for (int i = 0; i < message_count; ++i) {
    Message m;
    m.channel_id = static_cast<std::uint16_t>(channel_dist(rng));
    m.sequence = sequence[m.channel_id]++;
    t += (i % 7 == 3) ? 0 : 1000 + rng() % 1'000'000;  // some equal log times
    m.log_time_ns = disorder > 0 ? t - rng() % disorder : t;
    m.publish_time_ns = m.log_time_ns - rng() % 50'000;
    const int c = size_class(rng);
    const std::size_t size = c < 3    ? 0
                             : c < 90 ? 4 + rng() % 300
                             : c < 99 ? 1000 + rng() % 3000
                                      : 20'000;
    m.data.resize(size);
    for (std::size_t k = 0; k < size; ++k) {
      // CDR-ish: a 4-byte encapsulation header, then slowly varying words with noise, so that
      // zstd has something to compress but not everything.
      const int value = k < 4 ? int(k == 1) : k % 8 < 5 ? static_cast<int>(k) + i : byte_dist(rng);
      m.data[k] = static_cast<std::uint8_t>(value);
    }
    if (auto ok = writer->Write(m); !ok) return std::unexpected(ok.error());
    out.messages.push_back(std::move(m));
    if (i == message_count / 2) {
      const Metadata middle{"calibration", {{"knee_offset_rad", "0.0125"}}};
      if (auto ok = writer->AddMetadata(middle); !ok) return std::unexpected(ok.error());
      out.metadata.push_back(middle);
    }
  }
  if (auto ok = writer->Close(); !ok) return std::unexpected(ok.error());
  out.statistics = writer->statistics();
  return out;
}

}  // namespace triprtd::mcap::testing
