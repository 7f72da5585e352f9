#include "recording.h"

#include <unistd.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "triprtd/idl/schema.h"
#include "triprtd/mcap/mcap.h"

namespace triprtd::services {
namespace {

namespace fs = std::filesystem;

fs::path ScratchDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("triprtd_recording_" + std::to_string(getpid()) + "_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

const RecordedTopic kTorque{"KneeTorque", "triprtd::KneeTorque", "reliable_stream"};
const RecordedTopic kHealth{"Health", "triprtd::Health", "health"};

std::vector<std::uint8_t> Payload(int i, std::size_t size = 24) {
  std::vector<std::uint8_t> p(size);
  p[0] = 0;
  p[1] = 1;  // CDR little endian
  for (std::size_t k = 4; k < size; ++k)
    p[k] = static_cast<std::uint8_t>(i * 31 + static_cast<int>(k));
  return p;
}

struct ReadBack {
  std::vector<std::string> topics;
  std::vector<std::vector<std::uint8_t>> payloads;
  std::vector<std::uint64_t> log_times;
  mcap::Info info;
};

ReadBack Read(const fs::path& file) {
  ReadBack out;
  auto reader = mcap::Reader::Open(file);
  EXPECT_TRUE(reader) << reader.error().message;
  if (!reader) return out;
  auto info = reader->ReadInfo();
  EXPECT_TRUE(info) << info.error().message;
  if (info) out.info = *info;
  auto ok = reader->ForEachMessage(
      [&](const mcap::Channel& c, const mcap::Schema* s, const mcap::Message& m) {
        EXPECT_NE(s, nullptr);
        if (s != nullptr) {
          EXPECT_EQ(s->encoding, "omgidl");
          EXPECT_EQ(s->data, idl::SchemaText(s->name)) << "schema text of " << s->name;
        }
        EXPECT_EQ(c.message_encoding, "cdr");
        out.topics.push_back(c.topic);
        out.payloads.push_back(m.data);
        out.log_times.push_back(m.log_time_ns);
        return true;
      });
  EXPECT_TRUE(ok) << ok.error().message;
  return out;
}

TEST(RecordingTest, OneFileHoldsEveryMessageWithSchemasChannelsAndMetadata) {
  const fs::path dir = ScratchDir("one");
  RecordingOptions o;
  o.out = dir / "run.mcap";
  o.metadata = {{"software_version", "test"}, {"bundle_id", "abc"}};
  auto rec = Recording::Open(o);
  ASSERT_TRUE(rec) << rec.error().message;
  for (int i = 0; i < 100; ++i) {
    ASSERT_TRUE(rec->Write(i % 3 == 0 ? kHealth : kTorque, Payload(i), 1000 + i, 500 + i));
  }
  ASSERT_TRUE(rec->Close());
  ASSERT_EQ(rec->files().size(), 1u);
  EXPECT_EQ(rec->files()[0], o.out);
  EXPECT_FALSE(fs::exists(dir / "run.mcap.part"));
  EXPECT_EQ(rec->counts().at("Health"), 34u);
  EXPECT_EQ(rec->counts().at("KneeTorque"), 66u);

  const ReadBack back = Read(o.out);
  ASSERT_EQ(back.payloads.size(), 100u);
  for (int i = 0; i < 100; ++i) {
    EXPECT_EQ(back.payloads[i], Payload(i));
    EXPECT_EQ(back.topics[i], i % 3 == 0 ? "Health" : "KneeTorque");
    EXPECT_EQ(back.log_times[i], 1000u + i);
  }
  ASSERT_EQ(back.info.metadata.size(), 1u);
  EXPECT_EQ(back.info.metadata[0].name, "triprtd");
  EXPECT_EQ(back.info.metadata[0].entries.at("bundle_id"), "abc");
  ASSERT_EQ(back.info.channels.size(), 2u);
  for (const auto& c : back.info.channels)
    EXPECT_EQ(c.metadata.at("dds_type"), "triprtd::" + c.topic);
  fs::remove_all(dir);
}

// Split by size: several files, each self-contained, together every message in order.
TEST(RecordingTest, SplitsBySizeIntoSelfContainedFiles) {
  const fs::path dir = ScratchDir("bytes");
  RecordingOptions o;
  o.out = dir / "run.mcap";
  o.split_bytes = 16 * 1024;
  o.mcap.chunk_size = 4 * 1024;
  o.metadata = {{"bundle_id", "abc"}};
  auto rec = Recording::Open(o);
  ASSERT_TRUE(rec);
  const int n = 2000;
  for (int i = 0; i < n; ++i)
    ASSERT_TRUE(rec->Write(i % 2 ? kHealth : kTorque, Payload(i, 64), 1000 + i, 0));
  ASSERT_TRUE(rec->Close());
  ASSERT_GT(rec->files().size(), 3u);
  std::vector<std::vector<std::uint8_t>> all;
  for (std::size_t f = 0; f < rec->files().size(); ++f) {
    EXPECT_EQ(rec->files()[f], SplitFileName(o.out, static_cast<int>(f)));
    const ReadBack back = Read(rec->files()[f]);
    EXPECT_EQ(back.info.metadata.size(), 1u) << "file " << f << " has its own metadata";
    all.insert(all.end(), back.payloads.begin(), back.payloads.end());
    // A file stops at the first message past the limit: at most one chunk's worth over.
    EXPECT_LT(fs::file_size(rec->files()[f]), o.split_bytes + 2 * o.mcap.chunk_size + 4096);
  }
  ASSERT_EQ(all.size(), static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) EXPECT_EQ(all[i], Payload(i, 64));
  EXPECT_EQ(SplitFileName(dir / "run.mcap", 7), dir / "run_007.mcap");
  fs::remove_all(dir);
}

TEST(RecordingTest, SplitsByDuration) {
  const fs::path dir = ScratchDir("seconds");
  RecordingOptions o;
  o.out = dir / "run.mcap";
  o.split_seconds = 1.0;
  auto rec = Recording::Open(o);
  ASSERT_TRUE(rec);
  // 10 messages per second of log time for 3.5 s → files of 10, 10, 10, 5 messages.
  for (int i = 0; i < 35; ++i) ASSERT_TRUE(rec->Write(kTorque, Payload(i), 100'000'000ull * i, 0));
  ASSERT_TRUE(rec->Close());
  ASSERT_EQ(rec->files().size(), 4u);
  EXPECT_EQ(Read(rec->files()[0]).payloads.size(), 10u);
  EXPECT_EQ(Read(rec->files()[3]).payloads.size(), 5u);
  fs::remove_all(dir);
}

TEST(RecordingTest, CreatesTheDirectoryOrNamesWhyNot) {
  const fs::path dir = ScratchDir("mkdir");
  RecordingOptions o;
  o.out = dir / "a" / "b" / "run.mcap";
  auto rec = Recording::Open(o);
  ASSERT_TRUE(rec) << rec.error().message;
  ASSERT_TRUE(rec->Close());
  EXPECT_TRUE(fs::exists(o.out));
  // Below a regular file no directory can be made.
  o.out = dir / "a" / "b" / "run.mcap" / "x" / "run.mcap";
  auto refused = Recording::Open(o);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("cannot create the directory"), std::string::npos)
      << refused.error().message;
  fs::remove_all(dir);
}

TEST(RecordingTest, UnknownTypeIsAContractViolation) {
  const fs::path dir = ScratchDir("unknown");
  RecordingOptions o;
  o.out = dir / "run.mcap";
  auto rec = Recording::Open(o);
  ASSERT_TRUE(rec);
  EXPECT_THROW((void)rec->Write({"X", "triprtd::NoSuchType", "q"}, Payload(0), 1, 1),
               std::invalid_argument);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace triprtd::services
