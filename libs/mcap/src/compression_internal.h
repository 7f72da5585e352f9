#pragma once
/// CRC-32 (zlib's crc32, the checksum the spec names) and chunk (de)compression: zstd (libzstd)
/// and lz4 (liblz4's frame format, the one the spec names), the spec's two well-known ones.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "encoding_internal.h"
#include "triprtd/common/result.h"

namespace triprtd::mcap::internal {

/// CRC-32 (ISO-HDLC, as zlib) of `bytes` continued from `crc` (0 to start).
std::uint32_t Crc32(Bytes bytes, std::uint32_t crc = 0);

/// True for a level libzstd accepts (negative "fast" levels included).
bool ValidZstdLevel(int level);

/// A reusable zstd compression context.
class ZstdCompressor {
 public:
  explicit ZstdCompressor(int level);
  ~ZstdCompressor();
  ZstdCompressor(ZstdCompressor&&) noexcept;
  ZstdCompressor& operator=(ZstdCompressor&&) noexcept;

  /// Compresses `input` into `*output` (resized to the frame's size). Fails only on a zstd
  /// error, whose name is returned.
  Result<void> Compress(Bytes input, std::vector<std::uint8_t>* output);

 private:
  struct Context;
  std::unique_ptr<Context> context_;
  int level_;
};

/// The largest uncompressed chunk a reader accepts [bytes]: bigger is refused as absurd before
/// any allocation.
inline constexpr std::uint64_t kMaxUncompressedChunkSize = std::uint64_t{1} << 30;

/// Decompresses a chunk's zstd `records` into `*output` of exactly `uncompressed_size` bytes.
/// Refuses (without allocating) a size over kMaxUncompressedChunkSize or beyond what zstd can
/// expand `input` to, a frame whose declared content size differs, corrupt frames, and output
/// of any other size. The Error's message says what was wrong, without location.
Result<void> DecompressZstd(Bytes input, std::uint64_t uncompressed_size,
                            std::vector<std::uint8_t>* output);

/// Compresses `input` into one lz4 frame in `*output`, the content size in its header (so a
/// reader can check uncompressed_size before allocating) and a content checksum.
Result<void> CompressLz4(Bytes input, std::vector<std::uint8_t>* output);

/// Decompresses a chunk's lz4 `records` (one or more concatenated lz4 frames) into `*output` of
/// exactly `uncompressed_size` bytes, with DecompressZstd's refusals: a size over
/// kMaxUncompressedChunkSize or beyond what lz4 can expand `input` to (before allocating), a
/// frame whose declared content size exceeds it, corrupt or truncated frames, output of any
/// other size.
Result<void> DecompressLz4(Bytes input, std::uint64_t uncompressed_size,
                           std::vector<std::uint8_t>* output);

}  // namespace triprtd::mcap::internal
