// MCAP writer and reader throughput for recorder-sized messages: 200-byte CDR payloads (a
// 4-byte encapsulation header and 24 slowly varying doubles with sensor noise), 1 MiB chunks,
// zstd level 3 on and off. Each writer iteration records 20 000 messages into a fresh file in the
// temp directory, Close (summary, fsync, rename) included; each reader iteration opens a
// 100 000-message file and visits every message. Items are messages, bytes are payload bytes.
// Run: build/tests/bench/mcap_bench
#include <cmath>
#include <cstring>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <vector>

#include <benchmark/benchmark.h>

#include "triprtd/mcap/mcap.h"

namespace triprtd::mcap {
namespace {

constexpr std::size_t kPayloadSize = 200;

/// Payloads that look like sensor state: smooth signals plus noise, so zstd is neither idle
/// nor hopeless.
std::vector<std::vector<std::uint8_t>> Payloads(int count) {
  std::mt19937_64 rng(42);
  std::normal_distribution<double> noise(0.0, 1e-3);
  std::vector<std::vector<std::uint8_t>> out(count, std::vector<std::uint8_t>(kPayloadSize, 0));
  for (int i = 0; i < count; ++i) {
    out[i][1] = 0x01;  // CDR little-endian encapsulation
    for (int k = 0; k < 24; ++k) {
      const double v = std::sin(0.001 * i + 0.3 * k) + noise(rng);
      std::memcpy(out[i].data() + 4 + 8 * k, &v, sizeof v);
    }
  }
  return out;
}

const std::vector<std::vector<std::uint8_t>>& P() {
  static const auto payloads = Payloads(4096);
  return payloads;
}

std::filesystem::path BenchDir() {
  const auto dir = std::filesystem::temp_directory_path() / "triprtd_mcap_bench";
  std::filesystem::create_directories(dir);
  return dir;
}

void WriteFile(const std::filesystem::path& path, bool compress, int messages) {
  WriterOptions options;
  options.compress = compress;
  auto writer = Writer::Open(path, options);
  if (!writer) throw std::runtime_error(writer.error().message);
  const std::uint16_t schema = *writer->AddSchema("triprtd::SensorState", "omgidl", "struct S {};");
  const std::uint16_t channel = *writer->AddChannel(schema, "rt/sensor_state", "cdr");
  Message m;
  m.channel_id = channel;
  for (int i = 0; i < messages; ++i) {
    m.sequence = static_cast<std::uint32_t>(i);
    m.log_time_ns = 1'000'000ull * i;
    m.publish_time_ns = m.log_time_ns - 20'000;
    m.data = P()[i % P().size()];
    if (auto ok = writer->Write(m); !ok) throw std::runtime_error(ok.error().message);
  }
  if (auto ok = writer->Close(); !ok) throw std::runtime_error(ok.error().message);
}

template <bool kCompress>
void BM_Write(benchmark::State& state) {
  constexpr int kMessages = 20'000;
  const auto path = BenchDir() / (kCompress ? "write_zstd.mcap" : "write_raw.mcap");
  for (auto _ : state) WriteFile(path, kCompress, kMessages);
  state.SetItemsProcessed(state.iterations() * kMessages);
  state.SetBytesProcessed(state.iterations() * kMessages * static_cast<std::int64_t>(kPayloadSize));
  state.counters["file_MiB"] = static_cast<double>(std::filesystem::file_size(path)) / (1 << 20);
  std::filesystem::remove(path);
}

template <bool kCompress>
void BM_Read(benchmark::State& state) {
  constexpr int kMessages = 100'000;
  const auto path = BenchDir() / (kCompress ? "read_zstd.mcap" : "read_raw.mcap");
  WriteFile(path, kCompress, kMessages);
  std::uint64_t count = 0;
  for (auto _ : state) {
    auto reader = Reader::Open(path);
    if (!reader) throw std::runtime_error(reader.error().message);
    auto ok = reader->ForEachMessage([&](const Channel&, const Schema*, const Message& m) {
      benchmark::DoNotOptimize(m.data.data());
      ++count;
      return true;
    });
    if (!ok) throw std::runtime_error(ok.error().message);
  }
  benchmark::DoNotOptimize(count);
  state.SetItemsProcessed(state.iterations() * kMessages);
  state.SetBytesProcessed(state.iterations() * kMessages * static_cast<std::int64_t>(kPayloadSize));
  std::filesystem::remove(path);
}

void BM_ReadInfoFromSummary(benchmark::State& state) {
  const auto path = BenchDir() / "info.mcap";
  WriteFile(path, true, 100'000);
  for (auto _ : state) {
    auto reader = Reader::Open(path);
    auto info = reader->ReadInfo();
    benchmark::DoNotOptimize(info->statistics.message_count);
  }
  std::filesystem::remove(path);
}

BENCHMARK(BM_Write<true>)->Name("BM_Write_Zstd")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Write<false>)->Name("BM_Write_Uncompressed")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Read<true>)->Name("BM_Read_Zstd")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Read<false>)->Name("BM_Read_Uncompressed")->Unit(benchmark::kMillisecond);
BENCHMARK(BM_ReadInfoFromSummary)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace triprtd::mcap
