// Writes sample MCAP recordings into a directory, with `expected.json` saying what each holds,
// for the conformance check against the reference implementation (tools/mcap_check).
//   mcap_sample_writer OUT_DIR

#include <cstdio>
#include <fstream>
#include <map>

#include <nlohmann/json.hpp>

#include "mcap_samples.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR\n", argv[0]);
    return 2;
  }
  const std::filesystem::path dir = argv[1];
  using triprtd::mcap::WriterOptions;
  struct Sample {
    const char* file;
    WriterOptions options;
    int messages;
    std::uint64_t disorder = 0;  // log times out of order by up to this [ns]
  };
  WriterOptions zstd_small;
  zstd_small.chunk_size = 16 * 1024;
  WriterOptions raw_small = zstd_small;
  raw_small.compress = false;
  WriterOptions zstd_default;  // 1 MiB chunks
  WriterOptions fast;
  fast.zstd_level = -5;
  fast.chunk_size = 4 * 1024;
  const Sample samples[] = {
      {"sample_zstd.mcap", zstd_small, 5000},
      {"sample_raw.mcap", raw_small, 5000},
      {"sample_big_chunks.mcap", zstd_default, 20000},
      {"sample_fast_level.mcap", fast, 3000},
      {"sample_no_messages.mcap", zstd_small, 0},
      {"sample_out_of_order.mcap", zstd_small, 5000, 5'000'000},
  };
  nlohmann::json expected = nlohmann::json::object();
  std::uint64_t seed = 100;
  for (const Sample& s : samples) {
    auto written = triprtd::mcap::testing::WriteSample(dir / s.file, s.options, s.messages, seed++,
                                                       s.disorder);
    if (!written) {
      std::fprintf(stderr, "mcap_sample_writer: %s\n", written.error().message.c_str());
      return 1;
    }
    std::map<std::string, std::uint64_t> topics;
    for (const auto& m : written->messages) ++topics[written->channels[m.channel_id].topic];
    expected[s.file] = {
        {"messages", written->messages.size()}, {"channels", written->channels.size()},
        {"schemas", written->schemas.size()},   {"chunks", written->statistics.chunk_count},
        {"metadata", written->metadata.size()}, {"topics", topics},
    };
  }
  std::ofstream(dir / "expected.json") << expected.dump(2) << "\n";
  return 0;
}
