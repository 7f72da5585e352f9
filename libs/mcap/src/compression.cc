#include "compression_internal.h"

#include <lz4frame.h>
#include <zlib.h>
#include <zstd.h>

#include <sstream>

#include "triprtd/common/check.h"

namespace triprtd::mcap::internal {

namespace {

// What both decompressors refuse before allocating: a declared size over the reader's limit or
// over what `codec` can expand `input` to (`max_size`). True when there is nothing to do (an
// empty chunk needs no frame; `*output` cleared).
Result<bool> CheckDeclaredSize(Bytes input, std::uint64_t uncompressed_size, std::uint64_t max_size,
                               const char* codec, std::vector<std::uint8_t>* output) {
  if (input.empty() && uncompressed_size == 0) {
    output->clear();
    return true;
  }
  std::ostringstream why;
  if (uncompressed_size > kMaxUncompressedChunkSize) {
    why << "uncompressed_size " << uncompressed_size << " exceeds the reader's limit of "
        << kMaxUncompressedChunkSize << " bytes";
    return Fail(why.str());
  }
  if (uncompressed_size > max_size) {
    why << "uncompressed_size " << uncompressed_size << " is impossible for " << input.size()
        << " bytes of " << codec << " data";
    return Fail(why.str());
  }
  return false;
}

}  // namespace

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
  // A zstd block expands at most to 128 KiB from 4 bytes (an RLE block).
  constexpr std::uint64_t kMaxRatio = 32ULL * 1024;
  if (Result<bool> empty =
          CheckDeclaredSize(input, uncompressed_size, input.size() * kMaxRatio, "zstd", output);
      !empty || *empty) {
    return empty ? Result<void>{} : std::unexpected(empty.error());
  }
  std::ostringstream why;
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

Result<void> CompressLz4(Bytes input, std::vector<std::uint8_t>* output) {
  LZ4F_preferences_t prefs{};
  prefs.frameInfo.contentSize = input.size();
  prefs.frameInfo.contentChecksumFlag = LZ4F_contentChecksumEnabled;
  output->resize(LZ4F_compressFrameBound(input.size(), &prefs));
  const std::size_t n =
      LZ4F_compressFrame(output->data(), output->size(), input.data(), input.size(), &prefs);
  if (LZ4F_isError(n)) return Fail(std::string("lz4 compression failed: ") + LZ4F_getErrorName(n));
  output->resize(n);
  return {};
}

Result<void> DecompressLz4(Bytes input, std::uint64_t uncompressed_size,
                           std::vector<std::uint8_t>* output) {
  // An lz4 sequence turns at best ~1 byte into 255 (a match length byte of 255), plus room for
  // a small frame's header.
  constexpr std::uint64_t kMaxRatio = 256;
  constexpr std::uint64_t kHeaderRoom = 64;
  if (Result<bool> empty = CheckDeclaredSize(
          input, uncompressed_size, (input.size() + kHeaderRoom) * kMaxRatio, "lz4", output);
      !empty || *empty) {
    return empty ? Result<void>{} : std::unexpected(empty.error());
  }
  std::ostringstream why;
  LZ4F_dctx* dctx = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&dctx, LZ4F_VERSION))) {
    return Fail("lz4: cannot create a decompression context");
  }
  const std::unique_ptr<LZ4F_dctx, decltype(&LZ4F_freeDecompressionContext)> owner(
      dctx, &LZ4F_freeDecompressionContext);
  output->resize(static_cast<std::size_t>(uncompressed_size));
  std::size_t in_pos = 0, out_pos = 0;
  bool frame_start = true;
  while (in_pos < input.size()) {
    if (frame_start) {
      LZ4F_frameInfo_t info{};
      std::size_t header = input.size() - in_pos;
      const std::size_t hint = LZ4F_getFrameInfo(dctx, &info, input.data() + in_pos, &header);
      if (LZ4F_isError(hint))
        return Fail(std::string("records are not an lz4 frame: ") + LZ4F_getErrorName(hint));
      in_pos += header;
      if (info.contentSize != 0 && info.contentSize > uncompressed_size - out_pos) {
        why << "lz4 frame holds " << info.contentSize << " bytes but uncompressed_size leaves "
            << uncompressed_size - out_pos;
        return Fail(why.str());
      }
      frame_start = false;
    }
    std::size_t in_size = input.size() - in_pos;
    std::size_t out_size = output->size() - out_pos;
    const std::size_t hint = LZ4F_decompress(dctx, output->data() + out_pos, &out_size,
                                             input.data() + in_pos, &in_size, nullptr);
    if (LZ4F_isError(hint))
      return Fail(std::string("lz4 decompression failed: ") + LZ4F_getErrorName(hint));
    in_pos += in_size;
    out_pos += out_size;
    if (hint == 0) {
      frame_start = true;  // this frame is complete; another may follow
    } else if (in_size == 0 && out_size == 0) {
      // No progress with input left: the output is full, so the data decompress to more.
      why << "lz4 data decompress to more than uncompressed_size " << uncompressed_size;
      return Fail(why.str());
    }
  }
  if (!frame_start) return Fail("truncated lz4 frame: the records end inside it");
  if (out_pos != uncompressed_size) {
    why << "lz4 data decompress to " << out_pos << " bytes but uncompressed_size is "
        << uncompressed_size;
    return Fail(why.str());
  }
  return {};
}

}  // namespace triprtd::mcap::internal
