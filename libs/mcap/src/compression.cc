#include "compression_internal.h"

#include <zlib.h>
#include <zstd.h>

#include <sstream>

#include "triprtd/common/check.h"

namespace triprtd::mcap::internal {

std::uint32_t Crc32(Bytes bytes, std::uint32_t crc) {
  return static_cast<std::uint32_t>(crc32_z(crc, bytes.data(), bytes.size()));
}

bool ValidZstdLevel(int level) { return level >= ZSTD_minCLevel() && level <= ZSTD_maxCLevel(); }

struct ZstdCompressor::Context {
  ZSTD_CCtx* cctx = nullptr;
  ~Context() { ZSTD_freeCCtx(cctx); }
};

ZstdCompressor::ZstdCompressor(int level) : context_(std::make_unique<Context>()), level_(level) {
  context_->cctx = ZSTD_createCCtx();
  TRIPRTD_THROW_UNLESS(context_->cctx != nullptr, "ZSTD_createCCtx failed (out of memory)");
}

ZstdCompressor::~ZstdCompressor() = default;
ZstdCompressor::ZstdCompressor(ZstdCompressor&&) noexcept = default;
ZstdCompressor& ZstdCompressor::operator=(ZstdCompressor&&) noexcept = default;

Result<void> ZstdCompressor::Compress(Bytes input, std::vector<std::uint8_t>* output) {
  output->resize(ZSTD_compressBound(input.size()));
  // ZSTD_compressCCtx records the content size in the frame header, which lets readers check
  // the chunk's uncompressed_size against the frame before allocating.
  const std::size_t n = ZSTD_compressCCtx(context_->cctx, output->data(), output->size(),
                                          input.data(), input.size(), level_);
  if (ZSTD_isError(n)) return Fail(std::string("zstd compression failed: ") + ZSTD_getErrorName(n));
  output->resize(n);
  return {};
}

Result<void> DecompressZstd(Bytes input, std::uint64_t uncompressed_size,
                            std::vector<std::uint8_t>* output) {
  std::ostringstream why;
  if (input.empty() && uncompressed_size == 0) {  // an empty chunk needs no frame
    output->clear();
    return {};
  }
  if (uncompressed_size > kMaxUncompressedChunkSize) {
    why << "uncompressed_size " << uncompressed_size << " exceeds the reader's limit of "
        << kMaxUncompressedChunkSize << " bytes";
    return Fail(why.str());
  }
  // A zstd block expands at most to 128 KiB from 4 bytes (an RLE block); anything claiming more
  // than that ratio cannot be right and is refused before the output is allocated.
  constexpr std::uint64_t kMaxRatio = 32ULL * 1024;
  if (uncompressed_size > input.size() * kMaxRatio) {
    why << "uncompressed_size " << uncompressed_size << " is impossible for " << input.size()
        << " bytes of zstd data";
    return Fail(why.str());
  }
  const unsigned long long frame_size = ZSTD_getFrameContentSize(input.data(), input.size());
  if (frame_size == ZSTD_CONTENTSIZE_ERROR) return Fail("records are not a zstd frame");
  // Several frames may be concatenated, so only a first frame larger than the whole is wrong.
  if (frame_size != ZSTD_CONTENTSIZE_UNKNOWN && frame_size > uncompressed_size) {
    why << "zstd frame holds " << frame_size << " bytes but uncompressed_size is "
        << uncompressed_size;
    return Fail(why.str());
  }
  output->resize(static_cast<std::size_t>(uncompressed_size));
  const std::size_t n = ZSTD_decompress(output->data(), output->size(), input.data(), input.size());
  if (ZSTD_isError(n))
    return Fail(std::string("zstd decompression failed: ") + ZSTD_getErrorName(n));
  if (n != uncompressed_size) {
    why << "zstd data decompresses to " << n << " bytes but uncompressed_size is "
        << uncompressed_size;
    return Fail(why.str());
  }
  return {};
}

}  // namespace triprtd::mcap::internal
