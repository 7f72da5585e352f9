#include "triprtd/mcap/mcap.h"

#include <lz4frame.h>
#include <sys/resource.h>
#include <zlib.h>
#include <zstd.h>

#include <csignal>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <functional>
#include <random>
#include <set>

#include <tuple>

#include <gtest/gtest.h>

#include "mcap_samples.h"
#include "triprtd/common/check.h"

namespace triprtd::mcap {
namespace {

using testing::WriteSample;
using testing::WrittenSample;

std::filesystem::path FreshDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("triprtd_mcap_test_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::vector<std::uint8_t> ReadBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct ReadBack {
  std::vector<Message> messages;
  std::vector<Channel> channels;       // each message's channel
  std::vector<const Schema*> schemas;  // pointers are only compared against nullptr
  std::vector<std::string> schema_names;
};

Result<ReadBack> ReadAll(const Reader& reader) {
  ReadBack out;
  auto ok = reader.ForEachMessage([&](const Channel& c, const Schema* s, const Message& m) {
    out.messages.push_back(m);
    out.channels.push_back(c);
    out.schema_names.push_back(s ? s->name : "");
    return true;
  });
  if (!ok) return std::unexpected(ok.error());
  return out;
}

/// The statistics a correct file must have, computed from what was written.
Statistics ExpectedStatistics(const WrittenSample& w) {
  Statistics s;
  s.message_count = w.messages.size();
  s.schema_count = static_cast<std::uint16_t>(w.schemas.size());
  s.channel_count = static_cast<std::uint32_t>(w.channels.size());
  s.metadata_count = static_cast<std::uint32_t>(w.metadata.size());
  for (const Message& m : w.messages) {
    s.message_start_time_ns = s.channel_message_counts.empty()
                                  ? m.log_time_ns
                                  : std::min(s.message_start_time_ns, m.log_time_ns);
    s.message_end_time_ns = std::max(s.message_end_time_ns, m.log_time_ns);
    ++s.channel_message_counts[m.channel_id];
  }
  return s;
}

void ExpectSameAsWritten(const Reader& reader, const WrittenSample& w) {
  Result<ReadBack> read = ReadAll(reader);
  ASSERT_TRUE(read.has_value()) << read.error().message;
  ASSERT_EQ(read->messages.size(), w.messages.size());
  for (std::size_t i = 0; i < w.messages.size(); ++i) {
    ASSERT_EQ(read->messages[i], w.messages[i]) << "message " << i;
    const Channel& expected = w.channels[w.messages[i].channel_id];
    ASSERT_EQ(read->channels[i], expected) << "message " << i;
    const std::string schema = expected.schema_id ? w.schemas[expected.schema_id - 1].name : "";
    ASSERT_EQ(read->schema_names[i], schema) << "message " << i;
  }

  Result<Info> info = reader.ReadInfo();
  ASSERT_TRUE(info.has_value()) << info.error().message;
  EXPECT_EQ(info->library, "triprtd-mcap");
  EXPECT_EQ(info->profile, "");
  EXPECT_EQ(info->schemas, w.schemas);
  EXPECT_EQ(info->channels, w.channels);
  EXPECT_EQ(info->metadata, w.metadata);
  Statistics expected = ExpectedStatistics(w);
  expected.chunk_count = w.statistics.chunk_count;
  EXPECT_EQ(info->statistics, expected);
  EXPECT_EQ(info->statistics, w.statistics);
  EXPECT_EQ(info->chunks.size(), info->statistics.chunk_count);
  EXPECT_EQ(info->truncated_bytes, 0u);
}

WriterOptions SmallChunks(bool compress) {
  WriterOptions options;
  options.chunk_size = 8 * 1024;
  options.compress = compress;
  return options;
}

/// Writes 3000 sample messages with `options` into a fresh folder, checks the file reads back
/// exactly as written (with its summary), and hands its Info to `check`.
void ExpectRoundTrip(const std::string& name, const WriterOptions& options, std::uint64_t seed,
                     const std::function<void(const Info&)>& check) {
  const auto dir = FreshDir(name);
  auto written = WriteSample(dir / "a.mcap", options, 3000, seed);
  ASSERT_TRUE(written.has_value()) << written.error().message;
  auto reader = Reader::Open(dir / "a.mcap");
  ASSERT_TRUE(reader.has_value()) << reader.error().message;
  EXPECT_TRUE(reader->has_summary());
  ExpectSameAsWritten(*reader, *written);
  auto info = reader->ReadInfo();
  ASSERT_TRUE(info.has_value()) << info.error().message;
  EXPECT_TRUE(info->has_summary);
  check(*info);
  std::filesystem::remove_all(dir);
}

TEST(McapRoundTripTest, ZstdChunksGiveBackEveryMessageInOrder) {
  ExpectRoundTrip("zstd", SmallChunks(true), 1, [](const Info& info) {
    EXPECT_GT(info.statistics.chunk_count, 10u);
    for (const ChunkIndexEntry& c : info.chunks) {
      EXPECT_EQ(c.compression, "zstd");
      EXPECT_LT(c.compressed_size, c.uncompressed_size);
      EXPECT_LE(c.message_start_time_ns, c.message_end_time_ns);
    }
  });
}

TEST(McapRoundTripTest, Lz4ChunksGiveBackEveryMessageInOrder) {
  WriterOptions options = SmallChunks(true);
  options.compression = "lz4";
  ExpectRoundTrip("lz4", options, 1, [](const Info& info) {
    EXPECT_GT(info.statistics.chunk_count, 10u);
    for (const ChunkIndexEntry& c : info.chunks) {
      EXPECT_EQ(c.compression, "lz4");
      EXPECT_LT(c.compressed_size, c.uncompressed_size);
    }
  });
}

TEST(McapRoundTripTest, AttachmentsAreListedAndReadBackWithAndWithoutASummary) {
  const auto dir = FreshDir("attachments");
  const Attachment config{10, 5, "offline.yaml", "application/yaml", {'a', ':', ' ', '1', '\n'}};
  const Attachment empty{20, 6, "empty.bin", "application/octet-stream", {}};
  for (bool summary : {true, false}) {
    WriterOptions options = SmallChunks(true);
    options.write_summary = summary;
    const auto path = dir / (summary ? "with.mcap" : "without.mcap");
    {
      auto writer = Writer::Open(path, options);
      ASSERT_TRUE(writer.has_value()) << writer.error().message;
      const auto schema = writer->AddSchema("S", "omgidl", "struct S {};");
      ASSERT_TRUE(schema.has_value());
      const auto channel = writer->AddChannel(*schema, "rt/s", "cdr");
      ASSERT_TRUE(channel.has_value());
      ASSERT_TRUE(writer->Write({*channel, 1, 100, 100, {1, 2, 3}}));
      ASSERT_TRUE(writer->AddAttachment(config));
      ASSERT_TRUE(writer->Write({*channel, 2, 200, 200, {4}}));
      ASSERT_TRUE(writer->AddAttachment(empty));
      ASSERT_TRUE(writer->Close());
      EXPECT_EQ(writer->statistics().attachment_count, 2u);
    }
    auto reader = Reader::Open(path);
    ASSERT_TRUE(reader.has_value()) << reader.error().message;
    auto info = reader->ReadInfo();
    ASSERT_TRUE(info.has_value()) << info.error().message;
    EXPECT_EQ(info->statistics.attachment_count, 2u);
    ASSERT_EQ(info->attachments.size(), 2u) << (summary ? "from the index" : "from the scan");
    EXPECT_EQ(info->attachments[0].name, "offline.yaml");
    EXPECT_EQ(info->attachments[0].media_type, "application/yaml");
    EXPECT_EQ(info->attachments[0].data_size, 5u);
    EXPECT_EQ(info->attachments[0].log_time_ns, 10u);
    EXPECT_EQ(info->attachments[0].create_time_ns, 5u);
    EXPECT_EQ(info->attachments[1].data_size, 0u);
    auto first = reader->ReadAttachment(info->attachments[0]);
    ASSERT_TRUE(first.has_value()) << first.error().message;
    EXPECT_EQ(*first, config);
    auto second = reader->ReadAttachment(info->attachments[1]);
    ASSERT_TRUE(second.has_value()) << second.error().message;
    EXPECT_EQ(*second, empty);
    auto read = ReadAll(*reader);
    ASSERT_TRUE(read.has_value()) << read.error().message;
    EXPECT_EQ(read->messages.size(), 2u);
  }
  // The summary's index and the scan agree.
  auto with = Reader::Open(dir / "with.mcap");
  auto without = Reader::Open(dir / "without.mcap");
  ASSERT_TRUE(with.has_value() && without.has_value());
  auto a = with->ReadInfo(), b = without->ReadInfo();
  ASSERT_TRUE(a.has_value() && b.has_value());
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(a->attachments[i].name, b->attachments[i].name);
    EXPECT_EQ(a->attachments[i].length, b->attachments[i].length);
  }
  // A flipped data byte is a CRC mismatch naming the record's offset.
  std::vector<std::uint8_t> bytes = ReadBytes(dir / "without.mcap");
  const std::uint64_t at = b->attachments[0].offset;
  bytes[at + b->attachments[0].length - 4 - 2] ^= 0x01;  // inside the data, before the crc
  auto flipped = Reader::FromBytes(bytes, "flipped.mcap");
  ASSERT_TRUE(flipped.has_value());
  auto bad = flipped->ReadInfo();
  ASSERT_FALSE(bad.has_value());
  EXPECT_NE(bad.error().message.find("offset " + std::to_string(at) +
                                     ": Attachment 'offline.yaml': CRC mismatch"),
            std::string::npos)
      << bad.error().message;
  std::filesystem::remove_all(dir);
}

TEST(McapWriterTest, AnUnknownCompressionIsRefusedByName) {
  const auto dir = FreshDir("compression");
  WriterOptions options;
  options.compression = "gzip";
  auto writer = Writer::Open(dir / "a.mcap", options);
  ASSERT_FALSE(writer.has_value());
  EXPECT_NE(writer.error().message.find("WriterOptions.compression 'gzip' is not one of zstd, lz4"),
            std::string::npos)
      << writer.error().message;
  std::filesystem::remove_all(dir);
}

// Messages that arrive out of log-time order (a recorder's, from several writers) are put in
// order within each chunk (stable for equal times), none lost or changed: read in file order,
// the log time goes down only where a chunk ends; in one chunk, never.
TEST(McapRoundTripTest, EachChunkIsWrittenInLogTimeOrder) {
  const auto dir = FreshDir("order");
  for (const bool one_chunk : {true, false}) {
    WriterOptions options = SmallChunks(true);
    if (one_chunk) options.chunk_size = 16u << 20;
    auto written = WriteSample(dir / "a.mcap", options, 3000, 5, 5'000'000);
    ASSERT_TRUE(written.has_value()) << written.error().message;
    int descents_written = 0;
    for (std::size_t i = 1; i < written->messages.size(); ++i)
      descents_written += written->messages[i].log_time_ns < written->messages[i - 1].log_time_ns;
    ASSERT_GT(descents_written, 100) << "the sample is not out of order";
    auto reader = Reader::Open(dir / "a.mcap");
    ASSERT_TRUE(reader.has_value()) << reader.error().message;
    std::vector<Message> read;
    ASSERT_TRUE(reader->ForEachMessage([&](const Channel&, const Schema*, const Message& m) {
      read.push_back(m);
      return true;
    }));
    ASSERT_EQ(read.size(), written->messages.size());
    int descents = 0;
    for (std::size_t i = 1; i < read.size(); ++i)
      descents += read[i].log_time_ns < read[i - 1].log_time_ns;
    auto info = reader->ReadInfo();
    ASSERT_TRUE(info.has_value());
    EXPECT_LT(descents, static_cast<int>(info->statistics.chunk_count))
        << "one_chunk " << one_chunk;
    if (one_chunk) {
      EXPECT_EQ(info->statistics.chunk_count, 1u);
      EXPECT_EQ(descents, 0);
    }
    // The same messages: ordered by (log time, channel, sequence) both sides agree.
    const auto by_key = [](const Message& a, const Message& b) {
      return std::tie(a.log_time_ns, a.channel_id, a.sequence) <
             std::tie(b.log_time_ns, b.channel_id, b.sequence);
    };
    std::vector<Message> want = written->messages;
    std::stable_sort(want.begin(), want.end(), by_key);
    std::stable_sort(read.begin(), read.end(), by_key);
    for (std::size_t i = 0; i < want.size(); ++i) ASSERT_EQ(read[i], want[i]) << i;
    std::filesystem::remove(dir / "a.mcap");
  }
  std::filesystem::remove_all(dir);
}

TEST(McapRoundTripTest, UncompressedChunks) {
  ExpectRoundTrip("raw", SmallChunks(false), 2, [](const Info& info) {
    for (const ChunkIndexEntry& c : info.chunks) {
      EXPECT_EQ(c.compression, "");
      EXPECT_EQ(c.compressed_size, c.uncompressed_size);
    }
  });
}

TEST(McapRoundTripTest, SummaryLessScanEqualsSummary) {
  const auto dir = FreshDir("nosummary");
  for (bool compress : {true, false}) {
    WriterOptions with = SmallChunks(compress);
    WriterOptions without = with;
    without.write_summary = false;
    auto a = WriteSample(dir / "with.mcap", with, 2000, 3);
    auto b = WriteSample(dir / "without.mcap", without, 2000, 3);
    ASSERT_TRUE(a.has_value() && b.has_value());
    auto ra = Reader::Open(dir / "with.mcap");
    auto rb = Reader::Open(dir / "without.mcap");
    ASSERT_TRUE(ra.has_value()) << ra.error().message;
    ASSERT_TRUE(rb.has_value()) << rb.error().message;
    EXPECT_TRUE(ra->has_summary());
    EXPECT_FALSE(rb->has_summary());
    ExpectSameAsWritten(*rb, *b);
    auto ia = ra->ReadInfo();
    auto ib = rb->ReadInfo();
    ASSERT_TRUE(ia.has_value() && ib.has_value());
    EXPECT_TRUE(ia->has_summary);
    EXPECT_FALSE(ib->has_summary);
    ib->has_summary = true;
    EXPECT_EQ(*ia, *ib) << "compress=" << compress;
  }
  std::filesystem::remove_all(dir);
}

TEST(McapRoundTripTest, FileWithoutMessages) {
  const auto dir = FreshDir("empty");
  auto written = WriteSample(dir / "a.mcap", SmallChunks(true), 0, 4);
  ASSERT_TRUE(written.has_value()) << written.error().message;
  auto reader = Reader::Open(dir / "a.mcap");
  ASSERT_TRUE(reader.has_value()) << reader.error().message;
  ExpectSameAsWritten(*reader, *written);
  auto info = reader->ReadInfo();
  ASSERT_TRUE(info.has_value());
  EXPECT_EQ(info->statistics.message_start_time_ns, 0u);
  EXPECT_TRUE(info->chunks.empty());
  std::filesystem::remove_all(dir);
}

TEST(McapRoundTripTest, VisitorStopsEarly) {
  const auto dir = FreshDir("stop");
  ASSERT_TRUE(WriteSample(dir / "a.mcap", SmallChunks(true), 500, 5).has_value());
  auto reader = Reader::Open(dir / "a.mcap");
  ASSERT_TRUE(reader.has_value());
  int seen = 0;
  auto ok = reader->ForEachMessage(
      [&](const Channel&, const Schema*, const Message&) { return ++seen < 10; });
  EXPECT_TRUE(ok.has_value());
  EXPECT_EQ(seen, 10);
  std::filesystem::remove_all(dir);
}

// --- Hand decoding: the layout checked against the spec without the Reader. ---------------

constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};

struct Bytes {
  const std::vector<std::uint8_t>& b;
  std::uint64_t Le(std::uint64_t at, int n) const {
    TRIPRTD_THROW_UNLESS(at + n <= b.size(), "read past the end at " << at);
    std::uint64_t v = 0;
    for (int i = n - 1; i >= 0; --i) v = (v << 8) | b[at + i];
    return v;
  }
  std::uint8_t Op(std::uint64_t at) const { return static_cast<std::uint8_t>(Le(at, 1)); }
  std::uint64_t RecordSize(std::uint64_t at) const { return 9 + Le(at + 1, 8); }
  std::string Str(std::uint64_t* at) const {
    const std::uint64_t n = Le(*at, 4);
    TRIPRTD_THROW_UNLESS(*at + 4 + n <= b.size(), "string past the end");
    std::string s(b.begin() + *at + 4, b.begin() + *at + 4 + n);
    *at += 4 + n;
    return s;
  }
};

std::uint32_t Crc(const std::vector<std::uint8_t>& b, std::uint64_t begin, std::uint64_t end) {
  return static_cast<std::uint32_t>(crc32_z(0, b.data() + begin, end - begin));
}

struct HandChunk {
  std::uint64_t start = 0;
  std::uint64_t end = 0;  ///< of the last MessageIndex after it
  std::uint64_t messages = 0;
};

/// Decodes `file` by hand, checking the spec's layout; returns the chunks.
std::vector<HandChunk> CheckLayout(const std::vector<std::uint8_t>& file, bool compressed) {
  std::vector<HandChunk> chunks;
  const Bytes f{file};
  const std::uint64_t size = file.size();
  EXPECT_EQ(std::memcmp(file.data(), kMagic, 8), 0);
  EXPECT_EQ(std::memcmp(file.data() + size - 8, kMagic, 8), 0);
  EXPECT_EQ(f.Op(8), 0x01);  // Header

  const std::uint64_t footer = size - 8 - 29;
  EXPECT_EQ(f.Op(footer), 0x02);
  EXPECT_EQ(f.Le(footer + 1, 8), 20u);
  const std::uint64_t summary_start = f.Le(footer + 9, 8);
  const std::uint64_t summary_offset_start = f.Le(footer + 17, 8);
  const std::uint32_t summary_crc = static_cast<std::uint32_t>(f.Le(footer + 25, 4));
  EXPECT_EQ(f.Op(summary_start), 0x03) << "summary_start must point at a Schema record";

  // DataEnd right before the summary; its CRC covers every byte before it.
  const std::uint64_t data_end = summary_start - 13;
  EXPECT_EQ(f.Op(data_end), 0x0F);
  EXPECT_EQ(f.Le(data_end + 1, 8), 4u);
  EXPECT_EQ(f.Le(data_end + 9, 4), Crc(file, 0, data_end));
  // Summary CRC: summary start through the Footer's summary_offset_start field.
  EXPECT_EQ(summary_crc, Crc(file, summary_start, footer + 25));

  // Summary offsets: one per group, each group exactly records of its opcode.
  std::set<std::uint8_t> groups;
  std::uint64_t chunk_index_start = 0;
  std::uint64_t chunk_index_length = 0;
  for (std::uint64_t at = summary_offset_start; at < footer; at += f.RecordSize(at)) {
    EXPECT_EQ(f.Op(at), 0x0E);
    const auto op = static_cast<std::uint8_t>(f.Le(at + 9, 1));
    const std::uint64_t start = f.Le(at + 10, 8);
    const std::uint64_t length = f.Le(at + 18, 8);
    EXPECT_TRUE(groups.insert(op).second) << "two groups for opcode " << int(op);
    std::uint64_t r = start;
    for (; r < start + length; r += f.RecordSize(r)) EXPECT_EQ(f.Op(r), op);
    EXPECT_EQ(r, start + length);
    if (op == 0x08) {
      chunk_index_start = start;
      chunk_index_length = length;
    }
  }
  EXPECT_EQ(groups, (std::set<std::uint8_t>{0x03, 0x04, 0x08, 0x0B, 0x0D}));

  for (std::uint64_t at = chunk_index_start; at < chunk_index_start + chunk_index_length;
       at += f.RecordSize(at)) {
    std::uint64_t p = at + 9;
    const std::uint64_t start_time = f.Le(p, 8);
    const std::uint64_t end_time = f.Le(p + 8, 8);
    const std::uint64_t chunk_start = f.Le(p + 16, 8);
    const std::uint64_t chunk_length = f.Le(p + 24, 8);
    p += 32;
    std::map<std::uint16_t, std::uint64_t> mi_offsets;
    const std::uint64_t map_len = f.Le(p, 4);
    for (std::uint64_t q = p + 4; q < p + 4 + map_len; q += 10) {
      mi_offsets[static_cast<std::uint16_t>(f.Le(q, 2))] = f.Le(q + 2, 8);
    }
    p += 4 + map_len;
    const std::uint64_t mi_length = f.Le(p, 8);
    p += 8;
    const std::string compression = f.Str(&p);
    const std::uint64_t compressed_size = f.Le(p, 8);
    const std::uint64_t uncompressed_size = f.Le(p + 8, 8);
    EXPECT_EQ(compression, compressed ? "zstd" : "");

    // The Chunk record it points at.
    EXPECT_EQ(f.Op(chunk_start), 0x06);
    EXPECT_EQ(f.RecordSize(chunk_start), chunk_length);
    std::uint64_t c = chunk_start + 9;
    EXPECT_EQ(f.Le(c, 8), start_time);
    EXPECT_EQ(f.Le(c + 8, 8), end_time);
    EXPECT_EQ(f.Le(c + 16, 8), uncompressed_size);
    const auto chunk_crc = static_cast<std::uint32_t>(f.Le(c + 24, 4));
    c += 28;
    EXPECT_EQ(f.Str(&c), compression);
    EXPECT_EQ(f.Le(c, 8), compressed_size);
    c += 8;
    EXPECT_EQ(c + compressed_size, chunk_start + chunk_length);
    std::vector<std::uint8_t> records(uncompressed_size);
    if (compressed) {
      const std::size_t n =
          ZSTD_decompress(records.data(), records.size(), file.data() + c, compressed_size);
      EXPECT_EQ(n, uncompressed_size) << ZSTD_getErrorName(n);
    } else {
      std::copy_n(file.begin() + c, uncompressed_size, records.begin());
    }
    EXPECT_EQ(Crc(records, 0, records.size()), chunk_crc);

    // MessageIndex records right after the chunk, one per channel, pointing at Messages.
    const Bytes r{records};
    std::uint64_t entries = 0;
    std::uint64_t expected_mi = chunk_start + chunk_length;
    for (const auto& [channel, mi] : mi_offsets) {
      EXPECT_EQ(mi, expected_mi) << "MessageIndex records are contiguous after the chunk";
      EXPECT_EQ(f.Op(mi), 0x07);
      EXPECT_EQ(f.Le(mi + 9, 2), channel);
      const std::uint64_t array_len = f.Le(mi + 11, 4);
      EXPECT_EQ(f.RecordSize(mi), 9 + 2 + 4 + array_len);
      for (std::uint64_t e = mi + 15; e < mi + 15 + array_len; e += 16) {
        const std::uint64_t log_time = f.Le(e, 8);
        const std::uint64_t offset = f.Le(e + 8, 8);
        EXPECT_EQ(r.Op(offset), 0x05);
        EXPECT_EQ(r.Le(offset + 9, 2), channel);
        EXPECT_EQ(r.Le(offset + 9 + 6, 8), log_time);
        EXPECT_GE(log_time, start_time);
        EXPECT_LE(log_time, end_time);
        ++entries;
      }
      expected_mi += f.RecordSize(mi);
    }
    EXPECT_EQ(expected_mi - (chunk_start + chunk_length), mi_length);
    // Every Message in the chunk is indexed.
    std::uint64_t in_chunk = 0;
    for (std::uint64_t q = 0; q < records.size(); q += r.RecordSize(q)) in_chunk += r.Op(q) == 0x05;
    EXPECT_EQ(in_chunk, entries);
    chunks.push_back({chunk_start, expected_mi, entries});
  }
  return chunks;
}

TEST(McapLayoutTest, HandDecodedFileFollowsTheSpec) {
  const auto dir = FreshDir("layout");
  for (bool compress : {true, false}) {
    auto written = WriteSample(dir / "a.mcap", SmallChunks(compress), 1500, 6);
    ASSERT_TRUE(written.has_value()) << written.error().message;
    const std::vector<std::uint8_t> file = ReadBytes(dir / "a.mcap");
    const std::vector<HandChunk> chunks = CheckLayout(file, compress);
    std::uint64_t messages = 0;
    for (const HandChunk& c : chunks) messages += c.messages;
    EXPECT_EQ(messages, written->messages.size());
    EXPECT_EQ(chunks.size(), written->statistics.chunk_count);
  }
  std::filesystem::remove_all(dir);
}

// --- Writer behaviour. ---------------------------------------------------------------------

TEST(McapWriterTest, WritesPartFileAndRenamesOnClose) {
  const auto dir = FreshDir("rename");
  const auto path = dir / "rec.mcap";
  const auto part = dir / "rec.mcap.part";
  std::ofstream(path) << "an older recording";
  auto writer = Writer::Open(path);
  ASSERT_TRUE(writer.has_value()) << writer.error().message;
  EXPECT_EQ(writer->path(), path);
  auto schema = writer->AddSchema("triprtd::Health", "omgidl", "struct Health {};");
  auto channel = writer->AddChannel(*schema, "rt/health", "cdr");
  ASSERT_TRUE(channel.has_value());
  const std::uint64_t before = writer->bytes_written();
  ASSERT_TRUE(writer->Write({*channel, 0, 10, 9, std::vector<std::uint8_t>(100, 7)}).has_value());
  // The open chunk counts: one Message record (9 + 22 + 100 bytes), not yet in the file.
  EXPECT_EQ(writer->bytes_written(), before + 131);
  EXPECT_TRUE(std::filesystem::exists(part));
  EXPECT_EQ(ReadBytes(path).size(), std::string("an older recording").size());

  ASSERT_TRUE(writer->Close().has_value());
  EXPECT_FALSE(std::filesystem::exists(part));
  EXPECT_TRUE(std::filesystem::exists(path));
  EXPECT_TRUE(writer->Close().has_value()) << "Close is idempotent";
  EXPECT_EQ(writer->bytes_written(), std::filesystem::file_size(path));
  EXPECT_FALSE(writer->Write({*channel, 1, 11, 11, {}}).has_value()) << "closed";
  auto reader = Reader::Open(path);
  ASSERT_TRUE(reader.has_value()) << reader.error().message;
  std::filesystem::remove_all(dir);
}

TEST(McapWriterTest, DestroyedWithoutCloseLeavesATruncatedPartFile) {
  const auto dir = FreshDir("crash");
  const auto path = dir / "rec.mcap";
  {
    auto writer = Writer::Open(path, SmallChunks(true));
    ASSERT_TRUE(writer.has_value());
    auto channel = writer->AddChannel(0, "log/text", "json");
    for (std::uint32_t i = 0; i < 100; ++i) {
      ASSERT_TRUE(
          writer->Write({*channel, i, 1000 + i, 1000 + i, std::vector<std::uint8_t>(200, 1)})
              .has_value());
    }
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  const auto part = dir / "rec.mcap.part";
  ASSERT_TRUE(std::filesystem::exists(part));
  auto strict = Reader::Open(part);
  ASSERT_FALSE(strict.has_value());
  EXPECT_NE(strict.error().message.find("truncated"), std::string::npos) << strict.error().message;
  EXPECT_NE(strict.error().message.find(part.string()), std::string::npos);
  auto tolerant = Reader::Open(part, {.allow_truncated = true});
  ASSERT_TRUE(tolerant.has_value()) << tolerant.error().message;
  EXPECT_FALSE(tolerant->has_summary());
  auto read = ReadAll(*tolerant);
  ASSERT_TRUE(read.has_value()) << read.error().message;
  EXPECT_EQ(read->messages.size(), 100u) << "the open chunk is flushed by the destructor";
  auto info = tolerant->ReadInfo();
  ASSERT_TRUE(info.has_value());
  EXPECT_EQ(info->truncated_bytes, 0u);
  EXPECT_EQ(info->statistics.message_count, 100u);
  std::filesystem::remove_all(dir);
}

TEST(McapWriterTest, SchemaAndChannelIds) {
  const auto dir = FreshDir("ids");
  auto writer = Writer::Open(dir / "a.mcap");
  ASSERT_TRUE(writer.has_value());
  EXPECT_EQ(writer->AddSchema("A", "omgidl", "a").value(), 1);
  EXPECT_EQ(writer->AddSchema("B", "omgidl", "b").value(), 2);
  EXPECT_EQ(writer->AddSchema("A", "omgidl", "a").value(), 1) << "same schema, same id";
  EXPECT_EQ(writer->AddSchema("A", "omgidl", "a2").value(), 3) << "different text, new id";
  EXPECT_EQ(writer->AddChannel(1, "rt/a", "cdr").value(), 0);
  EXPECT_EQ(writer->AddChannel(0, "rt/no_schema", "json").value(), 1);
  auto bad = writer->AddChannel(9, "rt/bad", "cdr");
  ASSERT_FALSE(bad.has_value());
  EXPECT_NE(bad.error().message.find("schema_id 9"), std::string::npos) << bad.error().message;
  EXPECT_THROW((void)writer->Write({5, 0, 0, 0, {}}), ContractViolation);
  EXPECT_EQ(writer->statistics().schema_count, 3);
  EXPECT_EQ(writer->statistics().channel_count, 2u);
  ASSERT_TRUE(writer->Close().has_value());
  std::filesystem::remove_all(dir);
}

TEST(McapWriterTest, WriteFailureIsAnErrorNamingThePartFile) {
  // A file-size limit stands in for a full disk: write(2) fails with EFBIG past 64 KiB.
  const auto dir = FreshDir("full");
  const auto path = dir / "rec.mcap";
  struct rlimit old {};
  ASSERT_EQ(getrlimit(RLIMIT_FSIZE, &old), 0);
  std::signal(SIGXFSZ, SIG_IGN);
  struct rlimit limited = old;
  limited.rlim_cur = 64 * 1024;
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &limited), 0);
  Result<void> failed;
  {
    auto writer = Writer::Open(path, SmallChunks(false));
    ASSERT_TRUE(writer.has_value());
    auto channel = writer->AddChannel(0, "log/text", "json");
    for (std::uint32_t i = 0; i < 2000 && failed.has_value(); ++i) {
      failed = writer->Write({*channel, i, i, i, std::vector<std::uint8_t>(1000, 3)});
    }
    if (failed.has_value()) failed = writer->Close();
    ASSERT_FALSE(failed.has_value());
    auto again = writer->Close();
    ASSERT_FALSE(again.has_value()) << "the writer stays failed";
    EXPECT_EQ(again.error().message, failed.error().message);
  }
  ASSERT_EQ(setrlimit(RLIMIT_FSIZE, &old), 0);
  std::signal(SIGXFSZ, SIG_DFL);
  EXPECT_NE(failed.error().message.find((dir / "rec.mcap.part").string()), std::string::npos)
      << failed.error().message;
  EXPECT_NE(failed.error().message.find("failed"), std::string::npos) << failed.error().message;
  EXPECT_FALSE(std::filesystem::exists(path));
  std::filesystem::remove_all(dir);
}

TEST(McapWriterTest, OpenFailureNamesThePath) {
  auto writer = Writer::Open("/nonexistent_dir_for_mcap_test/rec.mcap");
  ASSERT_FALSE(writer.has_value());
  EXPECT_NE(writer.error().message.find("/nonexistent_dir_for_mcap_test/rec.mcap.part"),
            std::string::npos)
      << writer.error().message;
  WriterOptions options;
  options.zstd_level = 1000;
  const auto dir = FreshDir("level");
  auto level = Writer::Open(dir / "a.mcap", options);
  ASSERT_FALSE(level.has_value());
  EXPECT_NE(level.error().message.find("zstd_level"), std::string::npos);
  EXPECT_FALSE(std::filesystem::exists(dir / "a.mcap.part"));
  std::filesystem::remove_all(dir);
}

// --- Reader: corrupt and truncated input. --------------------------------------------------

/// A small multi-chunk recording (a few KiB) for the exhaustive tests.
struct SmallFile {
  WrittenSample written;
  std::vector<std::uint8_t> bytes;
};

SmallFile MakeSmallFile(bool compress, const std::string& name) {
  const auto dir = FreshDir(name);
  WriterOptions options;
  options.chunk_size = 512;
  options.compress = compress;
  auto written = WriteSample(dir / "small.mcap", options, 40, 7);
  TRIPRTD_THROW_UNLESS(written.has_value(), written.error().message);
  SmallFile f{std::move(*written), ReadBytes(dir / "small.mcap")};
  std::filesystem::remove_all(dir);
  return f;
}

/// Reads everything the Reader offers; never throws for any input (the test fails if it does).
struct Outcome {
  bool opened = false;
  bool info_ok = false;
  bool messages_ok = false;
  std::string error;
};

Outcome ReadEverything(std::vector<std::uint8_t> bytes, ReadOptions options) {
  Outcome out;
  auto reader = Reader::FromBytes(std::move(bytes), "fuzz.mcap", options);
  if (!reader) {
    out.error = reader.error().message;
    return out;
  }
  out.opened = true;
  auto info = reader->ReadInfo();
  out.info_ok = info.has_value();
  if (!info) out.error = info.error().message;
  std::uint64_t n = 0;
  auto ok = reader->ForEachMessage([&](const Channel&, const Schema*, const Message& m) {
    n += m.data.size();
    return true;
  });
  out.messages_ok = ok.has_value();
  if (!ok) out.error = ok.error().message;
  return out;
}

TEST(McapReaderTest, EveryTruncationIsRefusedUnlessAllowed) {
  const SmallFile f = MakeSmallFile(true, "truncate");
  const std::vector<HandChunk> chunks = CheckLayout(f.bytes, true);
  ASSERT_GE(chunks.size(), 3u);
  const Bytes b{f.bytes};
  const std::uint64_t header_end = 8 + b.RecordSize(8);
  // Ends of the top-level data-section records, up to and including DataEnd.
  std::vector<std::uint64_t> record_ends;
  for (std::uint64_t at = header_end;; at += b.RecordSize(at)) {
    record_ends.push_back(at + b.RecordSize(at));
    if (b.Op(at) == 0x0F) break;
  }

  for (std::size_t cut = 0; cut < f.bytes.size(); ++cut) {
    std::vector<std::uint8_t> prefix(f.bytes.begin(), f.bytes.begin() + cut);
    auto strict = Reader::FromBytes(prefix, "cut.mcap");
    ASSERT_FALSE(strict.has_value()) << "cut " << cut;
    EXPECT_NE(strict.error().message.find("truncated"), std::string::npos)
        << "cut " << cut << ": " << strict.error().message;

    auto tolerant = Reader::FromBytes(prefix, "cut.mcap", {.allow_truncated = true});
    if (cut < header_end) {
      EXPECT_FALSE(tolerant.has_value()) << "cut " << cut << ": no complete Header";
      continue;
    }
    ASSERT_TRUE(tolerant.has_value()) << "cut " << cut << ": " << tolerant.error().message;
    auto read = ReadAll(*tolerant);
    ASSERT_TRUE(read.has_value()) << "cut " << cut << ": " << read.error().message;
    // Exactly the messages of the chunks that end before the cut, in order.
    std::uint64_t expected = 0;
    for (const HandChunk& c : chunks) {
      if (c.start + b.RecordSize(c.start) <= cut) expected += c.messages;
    }
    ASSERT_EQ(read->messages.size(), expected) << "cut " << cut;
    for (std::size_t i = 0; i < expected; ++i) ASSERT_EQ(read->messages[i], f.written.messages[i]);
    auto info = tolerant->ReadInfo();
    ASSERT_TRUE(info.has_value()) << info.error().message;
    std::uint64_t complete = header_end;
    for (std::uint64_t end : record_ends) {
      if (end <= cut) complete = end;
    }
    EXPECT_EQ(info->truncated_bytes, cut - complete) << "cut " << cut;
    EXPECT_EQ(info->statistics.message_count, expected);
  }
  // The whole file is not truncated, with or without the option.
  auto whole = Reader::FromBytes(f.bytes, "whole.mcap", {.allow_truncated = true});
  ASSERT_TRUE(whole.has_value());
  EXPECT_TRUE(whole->has_summary());
}

TEST(McapReaderTest, EveryFlippedByteIsAnErrorOrAReadNeverACrash) {
  for (bool compress : {true, false}) {
    const SmallFile f = MakeSmallFile(compress, "flip");
    int errors = 0;
    for (std::size_t i = 0; i < f.bytes.size(); ++i) {
      std::vector<std::uint8_t> bytes = f.bytes;
      bytes[i] ^= 0xFF;
      for (bool tolerant : {false, true}) {
        Outcome o;
        ASSERT_NO_THROW(o = ReadEverything(bytes, {.allow_truncated = tolerant})) << "byte " << i;
        if (!o.error.empty()) {
          ++errors;
          EXPECT_EQ(o.error.rfind("fuzz.mcap: ", 0), 0u) << o.error;
        }
      }
    }
    // Nearly every byte is covered by a CRC or checked framing.
    EXPECT_GT(errors, static_cast<int>(f.bytes.size()));
  }
}

TEST(McapReaderTest, RandomMutationsNeverCrash) {
  const SmallFile f = MakeSmallFile(true, "mutate");
  std::mt19937_64 rng(20240611);
  for (int trial = 0; trial < 2000; ++trial) {
    std::vector<std::uint8_t> bytes = f.bytes;
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e) {
      const std::size_t at = rng() % bytes.size();
      switch (rng() % 4) {
        case 0: bytes[at] = static_cast<std::uint8_t>(rng()); break;
        case 1: bytes[at] ^= static_cast<std::uint8_t>(1u << (rng() % 8)); break;
        case 2:  // a run of 0xFF: huge lengths
          for (std::size_t k = at; k < std::min(bytes.size(), at + 1 + rng() % 8); ++k)
            bytes[k] = 0xFF;
          break;
        default:  // cut or drop a piece
          bytes.erase(bytes.begin() + static_cast<std::ptrdiff_t>(at),
                      bytes.begin() +
                          static_cast<std::ptrdiff_t>(std::min(bytes.size(), at + 1 + rng() % 16)));
          if (bytes.empty()) bytes.push_back(0);
          break;
      }
    }
    for (bool tolerant : {false, true}) {
      ASSERT_NO_THROW((void)ReadEverything(bytes, {.allow_truncated = tolerant}))
          << "trial " << trial;
    }
  }
}

TEST(McapReaderTest, FlippedPayloadByteIsAChunkCrcMismatch) {
  const SmallFile f = MakeSmallFile(false, "crc");
  auto reader = Reader::FromBytes(f.bytes, "crc.mcap");
  ASSERT_TRUE(reader.has_value());
  const ChunkIndexEntry chunk = reader->ReadInfo()->chunks.at(1);
  // The last byte of the chunk record is payload of its last message.
  std::vector<std::uint8_t> bytes = f.bytes;
  bytes[chunk.chunk_start_offset + chunk.chunk_length - 1] ^= 0x01;
  auto bad = Reader::FromBytes(bytes, "crc.mcap");
  ASSERT_TRUE(bad.has_value()) << "the summary is intact";
  auto read = ReadAll(*bad);
  ASSERT_FALSE(read.has_value());
  EXPECT_NE(read.error().message.find("CRC mismatch"), std::string::npos) << read.error().message;
  EXPECT_NE(read.error().message.find("offset " + std::to_string(chunk.chunk_start_offset)),
            std::string::npos)
      << read.error().message;

  // A byte outside chunks (the Metadata record): the data-section CRC at DataEnd.
  const Bytes b{f.bytes};
  std::uint64_t metadata = 0;
  for (std::uint64_t at = 8 + b.RecordSize(8); metadata == 0; at += b.RecordSize(at)) {
    if (b.Op(at) == 0x0C) metadata = at;
  }
  bytes = f.bytes;
  bytes[metadata + b.RecordSize(metadata) - 1] ^= 0x01;
  auto data = Reader::FromBytes(bytes, "crc.mcap");
  ASSERT_TRUE(data.has_value());
  auto data_read = ReadAll(*data);
  ASSERT_FALSE(data_read.has_value());
  EXPECT_NE(data_read.error().message.find("data section CRC mismatch"), std::string::npos)
      << data_read.error().message;

  // A byte in the summary: refused at Open.
  bytes = f.bytes;
  bytes[bytes.size() - 8 - 29 - 3] ^= 0x01;  // inside the last SummaryOffset record
  auto summary = Reader::FromBytes(bytes, "crc.mcap");
  ASSERT_FALSE(summary.has_value());
  EXPECT_NE(summary.error().message.find("summary CRC mismatch"), std::string::npos)
      << summary.error().message;
}

// --- Hand-built files: records the writer never produces. ----------------------------------

struct Builder {
  std::vector<std::uint8_t> b;
  void U8(std::uint64_t v) { b.push_back(static_cast<std::uint8_t>(v)); }
  void Le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) U8(v >> (8 * i));
  }
  void Str(const std::string& s) {
    Le(s.size(), 4);
    b.insert(b.end(), s.begin(), s.end());
  }
  void Record(std::uint8_t op, const std::vector<std::uint8_t>& content) {
    U8(op);
    Le(content.size(), 8);
    b.insert(b.end(), content.begin(), content.end());
  }
  void Magic() {
    for (std::uint8_t m : kMagic) U8(m);
  }
};

std::vector<std::uint8_t> Content(const std::function<void(Builder*)>& fill) {
  Builder c;
  fill(&c);
  return c.b;
}

/// magic, Header, `body`, DataEnd (CRC 0), Footer without summary, magic.
std::vector<std::uint8_t> HandFile(const std::function<void(Builder*)>& body) {
  Builder f;
  f.Magic();
  f.Record(0x01, Content([](Builder* c) {
             c->Str("");
             c->Str("hand");
           }));
  body(&f);
  f.Record(0x0F, Content([](Builder* c) { c->Le(0, 4); }));
  f.Record(0x02, Content([](Builder* c) {
             c->Le(0, 8);  // summary_start: no summary
             c->Le(0, 8);
             c->Le(0, 4);
           }));
  f.Magic();
  return f.b;
}

void SchemaRecord(Builder* f) {
  f->Record(0x03, Content([](Builder* c) {
              c->Le(1, 2);
              c->Str("S");
              c->Str("omgidl");
              c->Str("struct S {};");
            }));
}

void ChannelRecord(Builder* f) {
  f->Record(0x04, Content([](Builder* c) {
              c->Le(3, 2);  // channel 3
              c->Le(1, 2);
              c->Str("rt/s");
              c->Str("cdr");
              c->Le(0, 4);
            }));
}

void SchemaAndChannel(Builder* f) {
  SchemaRecord(f);
  ChannelRecord(f);
}

std::vector<std::uint8_t> MessageContent(std::uint16_t channel, std::uint64_t t) {
  return Content([&](Builder* c) {
    c->Le(channel, 2);
    c->Le(7, 4);
    c->Le(t, 8);
    c->Le(t, 8);
    c->Str("xy");  // payload: 4-byte length + 2 bytes, 6 bytes in all
  });
}

TEST(McapReaderTest, SkipsUnknownRecordsAndReadsUnchunkedMessages) {
  const auto file = HandFile([](Builder* f) {
    f->Record(0x80, {1, 2, 3});  // application extension
    SchemaAndChannel(f);
    f->Record(0x05, MessageContent(3, 100));
    f->Record(0x7E, {});  // reserved, unknown to this reader
    f->Record(0x05, MessageContent(3, 200));
  });
  auto reader = Reader::FromBytes(file, "hand.mcap");
  ASSERT_TRUE(reader.has_value()) << reader.error().message;
  EXPECT_FALSE(reader->has_summary());
  auto read = ReadAll(*reader);
  ASSERT_TRUE(read.has_value()) << read.error().message;
  ASSERT_EQ(read->messages.size(), 2u);
  EXPECT_EQ(read->messages[1].log_time_ns, 200u);
  EXPECT_EQ(read->messages[0].data.size(), 6u);
  EXPECT_EQ(read->channels[0].topic, "rt/s");
  EXPECT_EQ(read->schema_names[0], "S");
  auto info = reader->ReadInfo();
  ASSERT_TRUE(info.has_value());
  EXPECT_EQ(info->library, "hand");
  EXPECT_EQ(info->statistics.message_count, 2u);
  EXPECT_EQ(info->statistics.chunk_count, 0u);
  EXPECT_EQ(info->statistics.message_start_time_ns, 100u);
  EXPECT_EQ(info->statistics.message_end_time_ns, 200u);
}

TEST(McapReaderTest, MessageOnAnUnknownChannelIsAnError) {
  std::uint64_t message_offset = 0;
  const auto file = HandFile([&](Builder* f) {
    SchemaAndChannel(f);
    message_offset = f->b.size();
    f->Record(0x05, MessageContent(7, 100));
  });
  auto reader = Reader::FromBytes(file, "hand.mcap");
  ASSERT_TRUE(reader.has_value());
  auto read = ReadAll(*reader);
  ASSERT_FALSE(read.has_value());
  EXPECT_NE(read.error().message.find("channel id 7"), std::string::npos) << read.error().message;
  EXPECT_NE(read.error().message.find("offset " + std::to_string(message_offset)),
            std::string::npos)
      << read.error().message;
}

TEST(McapReaderTest, AbsurdChunkSizesAreRefusedBeforeAllocating) {
  for (std::uint64_t declared : {std::uint64_t{1} << 40, std::uint64_t{100} << 20}) {
    const auto file = HandFile([&](Builder* f) {
      SchemaAndChannel(f);
      f->Record(0x06, Content([&](Builder* c) {
                  c->Le(0, 8);
                  c->Le(0, 8);
                  c->Le(declared, 8);  // uncompressed_size
                  c->Le(0, 4);
                  c->Str("zstd");
                  c->Le(3, 8);
                  c->Le(0, 3);  // 3 bytes of "zstd" records
                }));
    });
    auto reader = Reader::FromBytes(file, "hand.mcap");
    ASSERT_TRUE(reader.has_value());
    auto read = ReadAll(*reader);
    ASSERT_FALSE(read.has_value());
    EXPECT_NE(read.error().message.find("uncompressed_size"), std::string::npos)
        << read.error().message;
  }
}

// --- lz4 chunks from another producer: liblz4's frame API with other settings than our
// writer's (no content size, 64 KiB linked blocks, two concatenated frames), and broken ones.

/// `count` message records on channel 3, as a chunk's uncompressed records.
std::vector<std::uint8_t> ChunkRecords(int count) {
  Builder r;
  for (int i = 0; i < count; ++i) r.Record(0x05, MessageContent(3, 1000 + i));
  return r.b;
}

std::vector<std::uint8_t> Lz4Frame(const std::vector<std::uint8_t>& data, bool content_size) {
  LZ4F_preferences_t prefs{};
  prefs.frameInfo.blockSizeID = LZ4F_max64KB;
  prefs.frameInfo.blockMode = LZ4F_blockLinked;
  if (content_size) prefs.frameInfo.contentSize = data.size();
  std::vector<std::uint8_t> out(LZ4F_compressFrameBound(data.size(), &prefs));
  const std::size_t n =
      LZ4F_compressFrame(out.data(), out.size(), data.data(), data.size(), &prefs);
  TRIPRTD_THROW_UNLESS(!LZ4F_isError(n), "LZ4F_compressFrame: " << LZ4F_getErrorName(n));
  out.resize(n);
  return out;
}

/// A file whose one chunk holds `records` compressed as `compression` and says it holds
/// `uncompressed_size` bytes; `*chunk_offset` is where the chunk record starts.
std::vector<std::uint8_t> ChunkFile(const std::string& compression,
                                    const std::vector<std::uint8_t>& records,
                                    std::uint64_t uncompressed_size, std::uint64_t* chunk_offset) {
  return HandFile([&](Builder* f) {
    SchemaAndChannel(f);
    *chunk_offset = f->b.size();
    f->Record(0x06, Content([&](Builder* c) {
                c->Le(1000, 8);
                c->Le(2000, 8);
                c->Le(uncompressed_size, 8);
                c->Le(0, 4);  // no CRC: the decompressor alone judges the bytes
                c->Str(compression);
                c->Le(records.size(), 8);
                c->b.insert(c->b.end(), records.begin(), records.end());
              }));
  });
}

TEST(McapReaderTest, Lz4ChunksFromAnotherProducerAreRead) {
  const std::vector<std::uint8_t> plain = ChunkRecords(8000);  // ~250 KiB: several blocks
  ASSERT_GT(plain.size(), 4u * 65536);
  const std::size_t half = plain.size() / 2;
  std::vector<std::uint8_t> two = Lz4Frame({plain.begin(), plain.begin() + half}, true);
  const std::vector<std::uint8_t> second = Lz4Frame({plain.begin() + half, plain.end()}, false);
  two.insert(two.end(), second.begin(), second.end());
  for (const auto& [what, records] :
       {std::pair{"one frame without content size", Lz4Frame(plain, false)},
        std::pair{"one frame with content size", Lz4Frame(plain, true)},
        std::pair{"two concatenated frames", two}}) {
    std::uint64_t at = 0;
    auto reader = Reader::FromBytes(ChunkFile("lz4", records, plain.size(), &at), "lz4.mcap");
    ASSERT_TRUE(reader.has_value()) << what;
    auto read = ReadAll(*reader);
    ASSERT_TRUE(read.has_value()) << what << ": " << read.error().message;
    ASSERT_EQ(read->messages.size(), 8000u) << what;
    EXPECT_EQ(read->messages.back().log_time_ns, 1000u + 7999u) << what;
  }
}

TEST(McapReaderTest, BrokenLz4ChunksAreRefusedNamingTheChunksOffset) {
  const std::vector<std::uint8_t> plain = ChunkRecords(3000);
  const std::vector<std::uint8_t> frame = Lz4Frame(plain, false);
  const std::vector<std::uint8_t> framed = Lz4Frame(plain, true);
  struct Case {
    const char* what;
    std::string compression;
    std::vector<std::uint8_t> records;
    std::uint64_t size;
    std::string says;
  };
  const std::vector<Case> cases = {
      {"truncated frame",
       "lz4",
       {frame.begin(), frame.end() - 7},
       plain.size(),
       "truncated lz4 frame"},
      {"declared larger", "lz4", frame, plain.size() + 10,
       "decompress to " + std::to_string(plain.size()) + " bytes"},
      {"declared smaller", "lz4", frame, plain.size() - 10, "decompress to more than"},
      {"content size over the declared size", "lz4", framed, plain.size() - 10,
       "lz4 frame holds " + std::to_string(plain.size())},
      {"not a frame", "lz4", plain, plain.size(), "not an lz4 frame"},
      {"an unknown compression", "brotli", frame, plain.size(), "unsupported compression 'brotli'"},
  };
  for (const Case& c : cases) {
    std::uint64_t at = 0;
    auto reader = Reader::FromBytes(ChunkFile(c.compression, c.records, c.size, &at), "bad.mcap");
    ASSERT_TRUE(reader.has_value()) << c.what;
    auto read = ReadAll(*reader);
    ASSERT_FALSE(read.has_value()) << c.what;
    EXPECT_NE(read.error().message.find(c.says), std::string::npos)
        << c.what << ": " << read.error().message;
    EXPECT_NE(read.error().message.find("offset " + std::to_string(at)), std::string::npos)
        << c.what << ": " << read.error().message;
  }
}

// --- Summaries that leave out what the spec lets them leave out. ----------------------------

/// magic, Header, `body`, DataEnd, `summary` (its offset in `*summary_at`), Footer, magic.
std::vector<std::uint8_t> HandFileWithSummary(const std::function<void(Builder*)>& body,
                                              const std::function<void(Builder*)>& summary,
                                              std::uint64_t* summary_at = nullptr) {
  Builder f;
  f.Magic();
  f.Record(0x01, Content([](Builder* c) {
             c->Str("");
             c->Str("hand");
           }));
  body(&f);
  f.Record(0x0F, Content([](Builder* c) { c->Le(0, 4); }));
  const std::uint64_t start = f.b.size();
  if (summary_at != nullptr) *summary_at = start;
  summary(&f);
  f.Record(0x02, Content([&](Builder* c) {
             c->Le(start, 8);
             c->Le(0, 8);  // no summary offset section
             c->Le(0, 4);
           }));
  f.Magic();
  return f.b;
}

/// Statistics for `messages` messages on channel 3, one schema and one channel.
void Statistics3(Builder* f, std::uint64_t messages, std::uint32_t metadata = 0) {
  f->Record(0x0B, Content([&](Builder* c) {
              c->Le(messages, 8);
              c->Le(1, 2);  // schema_count
              c->Le(1, 4);  // channel_count
              c->Le(0, 4);  // attachment_count
              c->Le(metadata, 4);
              c->Le(0, 4);  // chunk_count
              c->Le(100, 8);
              c->Le(200, 8);
              c->Le(10, 4);  // channel_message_counts: one entry of 2 + 8 bytes
              c->Le(3, 2);
              c->Le(messages, 8);
            }));
}

void TwoMessages(Builder* f) {
  SchemaAndChannel(f);
  f->Record(0x05, MessageContent(3, 100));
  f->Record(0x05, MessageContent(3, 200));
}

// Records may grow fields in later versions of the format: bytes after the fields a reader
// knows are skipped (spec "Records"), in the data section and in the summary alike.
TEST(McapReaderTest, PaddingAfterTheKnownFieldsOfARecordIsSkipped) {
  const auto padded = [](std::uint8_t op, std::vector<std::uint8_t> content) {
    return [op, content](Builder* f) mutable {
      content.insert(content.end(), {0xAA, 0xBB, 0xCC});
      f->Record(op, content);
    };
  };
  Builder plain;
  SchemaAndChannel(&plain);
  // The Schema and Channel records as SchemaAndChannel writes them, each with 3 bytes more.
  const auto schema = std::vector<std::uint8_t>(plain.b.begin() + 9, plain.b.begin() + 42);
  const auto channel = std::vector<std::uint8_t>(plain.b.begin() + 42 + 9, plain.b.end());
  const auto body = [&](Builder* f) {
    padded(0x03, schema)(f);
    padded(0x04, channel)(f);
    f->Record(0x05, MessageContent(3, 100));
  };
  for (bool with_summary : {false, true}) {
    const auto file = with_summary ? HandFileWithSummary(body,
                                                         [&](Builder* f) {
                                                           padded(0x03, schema)(f);
                                                           padded(0x04, channel)(f);
                                                           Statistics3(f, 1);
                                                         })
                                   : HandFile(body);
    auto reader = Reader::FromBytes(file, "padded.mcap");
    ASSERT_TRUE(reader.has_value()) << reader.error().message;
    auto info = reader->ReadInfo();
    ASSERT_TRUE(info.has_value()) << info.error().message;
    ASSERT_EQ(info->channels.size(), 1u);
    EXPECT_EQ(info->channels[0].topic, "rt/s");
    ASSERT_EQ(info->schemas.size(), 1u);
    EXPECT_EQ(info->schemas[0].data, "struct S {};");
    auto read = ReadAll(*reader);
    ASSERT_TRUE(read.has_value()) << read.error().message;
    EXPECT_EQ(read->messages.size(), 1u);
  }
}

TEST(McapReaderTest, ChannelsAndSchemasTheSummaryLeavesOutAreTakenFromTheData) {
  // Statistics only: allowed when no Chunk Index is written (spec "Summary Section").
  auto only_statistics = Reader::FromBytes(
      HandFileWithSummary(TwoMessages, [](Builder* f) { Statistics3(f, 2); }), "stats.mcap");
  ASSERT_TRUE(only_statistics.has_value()) << only_statistics.error().message;
  Result<Info> info = only_statistics->ReadInfo();
  ASSERT_TRUE(info.has_value()) << info.error().message;
  ASSERT_EQ(info->channels.size(), 1u);
  EXPECT_EQ(info->channels[0].topic, "rt/s");
  ASSERT_EQ(info->schemas.size(), 1u);
  EXPECT_EQ(info->schemas[0].name, "S");
  EXPECT_EQ(info->statistics.message_count, 2u);
  // The Channel repeated, its Schema not: the channel still has its schema.
  auto channel_only = Reader::FromBytes(HandFileWithSummary(TwoMessages,
                                                            [](Builder* f) {
                                                              ChannelRecord(f);
                                                              Statistics3(f, 2);
                                                            }),
                                        "channel_only.mcap");
  ASSERT_TRUE(channel_only.has_value()) << channel_only.error().message;
  info = channel_only->ReadInfo();
  ASSERT_TRUE(info.has_value()) << info.error().message;
  ASSERT_EQ(info->schemas.size(), 1u) << "the channel's schema was left schemaless";
  EXPECT_EQ(info->schemas[0].id, 1);
  ASSERT_EQ(info->channels.size(), 1u);
  EXPECT_EQ(info->channels[0].schema_id, 1);
}

TEST(McapReaderTest, MetadataWithoutAMetadataIndexIsListed) {
  const auto body = [](Builder* f) {
    TwoMessages(f);
    f->Record(0x0C, Content([](Builder* c) {
                c->Str("run");
                Builder map;
                map.Str("seed");
                map.Str("2");
                c->Le(map.b.size(), 4);
                c->b.insert(c->b.end(), map.b.begin(), map.b.end());
              }));
  };
  auto reader = Reader::FromBytes(HandFileWithSummary(body,
                                                      [](Builder* f) {
                                                        SchemaAndChannel(f);
                                                        Statistics3(f, 2, /*metadata=*/1);
                                                      }),
                                  "metadata.mcap");
  ASSERT_TRUE(reader.has_value()) << reader.error().message;
  Result<Info> info = reader->ReadInfo();
  ASSERT_TRUE(info.has_value()) << info.error().message;
  ASSERT_EQ(info->metadata.size(), 1u) << "Statistics say 1, no Metadata Index was written";
  EXPECT_EQ(info->metadata[0].name, "run");
  EXPECT_EQ(info->metadata[0].entries.at("seed"), "2");
}

TEST(McapReaderTest, ASchemaThatDiffersBetweenSummaryAndDataIsRefusedNamingBothOffsets) {
  std::uint64_t summary_at = 0;
  const auto file = HandFileWithSummary(
      TwoMessages,
      [](Builder* f) {
        f->Record(0x03, Content([](Builder* c) {
                    c->Le(1, 2);
                    c->Str("S");
                    c->Str("omgidl");
                    c->Str("struct S { long x; };");  // not the data section's definition
                  }));
        Statistics3(f, 2);
        // Channel 3 left out: the reader must scan, and meets schema 1 again.
      },
      &summary_at);
  auto reader = Reader::FromBytes(file, "conflict.mcap");
  ASSERT_TRUE(reader.has_value()) << reader.error().message;
  Result<Info> info = reader->ReadInfo();
  ASSERT_FALSE(info.has_value());
  const std::uint64_t data_schema_at = 8 + 1 + 8 + 4 + 0 + 4 + 4;  // magic, Header("", "hand")
  EXPECT_NE(info.error().message.find("schema id 1 differs from its record at offset " +
                                      std::to_string(summary_at)),
            std::string::npos)
      << info.error().message;
  EXPECT_NE(info.error().message.find("offset " + std::to_string(data_schema_at) + ":"),
            std::string::npos)
      << info.error().message;
}

TEST(McapReaderTest, ErrorsNameTheFile) {
  auto missing = Reader::Open("/nonexistent_dir_for_mcap_test/x.mcap");
  ASSERT_FALSE(missing.has_value());
  EXPECT_NE(missing.error().message.find("/nonexistent_dir_for_mcap_test/x.mcap"),
            std::string::npos);
  auto not_mcap =
      Reader::FromBytes({'h', 'e', 'l', 'l', 'o', ' ', 'w', 'o', 'r', 'l', 'd'}, "x.txt");
  ASSERT_FALSE(not_mcap.has_value());
  EXPECT_NE(not_mcap.error().message.find("x.txt: not an MCAP file"), std::string::npos)
      << not_mcap.error().message;
}

}  // namespace
}  // namespace triprtd::mcap
