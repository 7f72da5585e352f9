// libFuzzer entry point for the reader's summary merge (libs/mcap/src/reader.cc): a recording
// written by the library without a summary, then given a summary of the input's choosing — any
// subset of its Schema and Channel records, with or without Statistics — which the spec allows.
// Oracle: ReadInfo must list exactly the schemas, channels, metadata and attachments that the
// summary-less file's scan lists, whatever the summary leaves out. The input also picks the
// content: channel count, message count and channels, compression, metadata and attachments.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "compression_internal.h"
#include "encoding_internal.h"
#include "records_internal.h"
#include "triprtd/mcap/mcap.h"

namespace {

using namespace triprtd::mcap;

struct Input {
  const std::uint8_t* p;
  std::size_t n;
  std::uint8_t Next() {
    if (n == 0) return 0;
    --n;
    return *p++;
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Input in{data, size};
  const int channels = 1 + in.Next() % 4;
  const int messages = in.Next() % 40;
  const std::uint8_t compression = in.Next() % 3;
  const std::uint8_t extras = in.Next();
  const std::uint8_t keep_schemas = in.Next(), keep_channels = in.Next();
  const bool statistics = (in.Next() & 1) != 0;

  WriterOptions options;
  options.chunk_size = 64 + 32 * (extras % 8);
  options.compress = compression != 0;
  options.compression = compression == 2 ? "lz4" : "zstd";
  options.write_summary = false;
  const auto path = std::filesystem::temp_directory_path() /
                    ("triprtd_merge_fuzz." + std::to_string(::getpid()) + ".mcap");
  {
    auto writer = Writer::Open(path, options);
    if (!writer) __builtin_trap();
    std::vector<std::uint16_t> ids;
    for (int c = 0; c < channels; ++c) {
      std::uint16_t schema = 0;
      if (c % 2 == 0) {
        auto s = writer->AddSchema("S" + std::to_string(c), "omgidl", "struct S {};");
        if (!s) __builtin_trap();
        schema = *s;
      }
      auto id = writer->AddChannel(schema, "t" + std::to_string(c), "cdr");
      if (!id) __builtin_trap();
      ids.push_back(*id);
    }
    for (int m = 0; m < messages; ++m) {
      const std::uint8_t b = in.Next();
      if (!writer->Write({ids[b % ids.size()],
                          static_cast<std::uint32_t>(m),
                          static_cast<std::uint64_t>(b),
                          0,
                          {b, b}})) {
        __builtin_trap();
      }
      if (m == 3 && (extras & 0x10) != 0 && !writer->AddMetadata({"m", {{"k", "v"}}}))
        __builtin_trap();
      if (m == 5 && (extras & 0x20) != 0 &&
          !writer->AddAttachment({1, 2, "a.txt", "text/plain", {b}}))
        __builtin_trap();
    }
    if (!writer->Close()) __builtin_trap();
  }
  std::ifstream file(path, std::ios::binary);
  std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(file),
                                  std::istreambuf_iterator<char>()};
  std::filesystem::remove(path);
  auto plain = Reader::FromBytes(bytes, "plain.mcap");
  if (!plain) __builtin_trap();
  auto scanned = plain->ReadInfo();
  if (!scanned) __builtin_trap();

  // The same data section with a summary of the input's choosing: Footer and magic replaced.
  constexpr std::size_t kTail = internal::kFooterAndMagicSize;
  bytes.resize(bytes.size() - kTail);
  const std::uint64_t summary_start = bytes.size();
  internal::ByteWriter out(&bytes);
  for (std::size_t i = 0; i < scanned->schemas.size(); ++i) {
    if ((keep_schemas >> (i % 8) & 1) != 0) internal::EncodeSchema(scanned->schemas[i], &out);
  }
  for (std::size_t i = 0; i < scanned->channels.size(); ++i) {
    if ((keep_channels >> (i % 8) & 1) != 0) internal::EncodeChannel(scanned->channels[i], &out);
  }
  if (statistics) internal::EncodeStatistics(scanned->statistics, &out);
  internal::EncodeFooter({summary_start, 0, 0}, &out);
  out.Raw(internal::Bytes(internal::kMagic));
  auto merged_reader = Reader::FromBytes(bytes, "merged.mcap");
  if (!merged_reader) __builtin_trap();
  auto merged = merged_reader->ReadInfo();
  if (!merged) __builtin_trap();
  if (merged->schemas != scanned->schemas || merged->channels != scanned->channels ||
      merged->metadata != scanned->metadata ||
      merged->attachments.size() != scanned->attachments.size()) {
    __builtin_trap();
  }
  return 0;
}
