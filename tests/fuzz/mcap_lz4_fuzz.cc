// libFuzzer entry point for the MCAP reader's lz4 path (libs/mcap/src/compression.cc): any
// bytes as a chunk's lz4 records with any declared uncompressed size must give an Error or
// exactly that many bytes — never a crash, hang or unbounded allocation; and whatever the bytes,
// compressing them and decompressing the frame gives them back (the round trip is the oracle).
// Input: 4 bytes of declared size (little endian), then the records.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "compression_internal.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace triprtd::mcap::internal;
  if (size < 4) return 0;
  const std::uint64_t declared = std::uint64_t{data[0]} | std::uint64_t{data[1]} << 8 |
                                 std::uint64_t{data[2]} << 16 | std::uint64_t{data[3]} << 24;
  const Bytes records(data + 4, size - 4);
  std::vector<std::uint8_t> out;
  if (DecompressLz4(records, declared, &out) && out.size() != declared) __builtin_trap();
  std::vector<std::uint8_t> frame, back;
  if (!CompressLz4(records, &frame)) __builtin_trap();
  if (!DecompressLz4(frame, records.size(), &back)) __builtin_trap();
  if (back.size() != records.size() || !std::equal(back.begin(), back.end(), records.begin())) {
    __builtin_trap();
  }
  return 0;
}
