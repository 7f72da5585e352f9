// libFuzzer entry point for the MCAP reader: any bytes must give an Error or a successful read,
// never a crash, hang, throw or unbounded allocation. Built with TRIPRTD_FUZZ (tools/fuzz.sh;
// clang >= 16, -fsanitize=fuzzer,address,undefined). Seed corpus: small recordings written by
// fuzz_seeds with the MCAP tests' sample writer (chunked, zstd and raw, without summary, empty).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "triprtd/mcap/mcap.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using triprtd::mcap::Reader;
  for (const bool tolerant : {false, true}) {
    auto reader = Reader::FromBytes(std::vector<std::uint8_t>(data, data + size), "fuzz.mcap",
                                    {.allow_truncated = tolerant});
    if (!reader) continue;
    (void)reader->ReadInfo();
    std::size_t bytes = 0;
    (void)reader->ForEachMessage([&](const triprtd::mcap::Channel&, const triprtd::mcap::Schema*,
                                     const triprtd::mcap::Message& m) {
      bytes += m.data.size();
      return true;
    });
  }
  return 0;
}
