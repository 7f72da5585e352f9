#pragma once
/// MCAP serialization primitives (spec "Serialization"): little-endian fixed-width integers,
/// String = uint32 length + bytes, Map/Array = uint32 byte length + entries, and the record
/// framing <opcode uint8><content length uint64><content>.

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace triprtd::mcap::internal {

using Bytes = std::span<const std::uint8_t>;

/// "\x89MCAP0\r\n" at both ends of every file (spec "Magic").
inline constexpr std::array<std::uint8_t, 8> kMagic = {0x89, 'M', 'C', 'A', 'P', 0x30, '\r', '\n'};

/// Record opcodes (spec "Records"); 0x80-0xFF are application extensions.
enum class Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

/// opcode + uint64 content length.
inline constexpr std::uint64_t kRecordPrefixSize = 9;
/// Footer content: summary_start, summary_offset_start, summary_crc.
inline constexpr std::uint64_t kFooterContentSize = 8 + 8 + 4;
/// Footer record plus trailing magic: what a finished file ends with.
inline constexpr std::uint64_t kFooterAndMagicSize = kRecordPrefixSize + kFooterContentSize + 8;
/// Message content before the payload: channel_id, sequence, log_time, publish_time.
inline constexpr std::uint64_t kMessagePrefixSize = 2 + 4 + 8 + 8;

/// "Chunk", "opcode 0x80", ...: for error messages.
std::string OpName(std::uint8_t opcode);

/// Appends little-endian fields to a byte vector.
class ByteWriter {
 public:
  explicit ByteWriter(std::vector<std::uint8_t>* out) : out_(out) {}

  void U8(std::uint8_t v) { out_->push_back(v); }
  void U16(std::uint16_t v) { Le(v, 2); }
  void U32(std::uint32_t v) { Le(v, 4); }
  void U64(std::uint64_t v) { Le(v, 8); }
  void Raw(Bytes bytes) { out_->insert(out_->end(), bytes.begin(), bytes.end()); }
  void Raw(std::string_view s) { out_->insert(out_->end(), s.begin(), s.end()); }
  /// uint32 length + bytes (contract: fits in uint32).
  void String(std::string_view s);
  /// Map<string, string>: uint32 byte length + (key, value) strings.
  void StringMap(const std::map<std::string, std::string>& map);
  /// Map<uint16, uint64>.
  void U16U64Map(const std::map<std::uint16_t, std::uint64_t>& map);

  /// Writes the opcode and a zero length that EndRecord fills in; returns the position for it.
  std::size_t BeginRecord(Op op);
  /// Patches the content length of the record begun at `begin`; returns the record's full size.
  std::uint64_t EndRecord(std::size_t begin);

  std::size_t size() const { return out_->size(); }
  /// The bytes written from `begin` on (valid until the next write).
  Bytes Since(std::size_t begin) const { return Bytes(*out_).subspan(begin); }

 private:
  void Le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_->push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  std::vector<std::uint8_t>* out_;
};

/// Little-endian load from at least `n` bytes at `p`.
inline std::uint64_t LoadLe(const std::uint8_t* p, int n) {
  std::uint64_t v = 0;
  for (int i = n - 1; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

/// Bounds-checked cursor over a record's content: every read returns false (and reads
/// nothing) when the field would run past the end, so callers never touch bytes that are not
/// there and never allocate more than the bytes present.
class ByteReader {
 public:
  explicit ByteReader(Bytes bytes) : bytes_(bytes) {}

  std::size_t offset() const { return pos_; }
  std::size_t remaining() const { return bytes_.size() - pos_; }

  bool U8(std::uint8_t* v) { return Fixed(v, 1); }
  bool U16(std::uint16_t* v) { return Fixed(v, 2); }
  bool U32(std::uint32_t* v) { return Fixed(v, 4); }
  bool U64(std::uint64_t* v) { return Fixed(v, 8); }
  /// `n` bytes as a view into the underlying buffer.
  bool Take(std::uint64_t n, Bytes* out);
  /// uint32 length + that many bytes (the body of a String, Map or Array); on failure the
  /// position is unchanged.
  bool Prefixed(Bytes* out);
  /// uint32 length + bytes (String, and Schema.data which has the same layout).
  bool String(std::string* s);
  bool StringMap(std::map<std::string, std::string>* map);
  bool U16U64Map(std::map<std::uint16_t, std::uint64_t>* map);

 private:
  template <typename T>
  bool Fixed(T* v, int n) {
    if (remaining() < static_cast<std::size_t>(n)) return false;
    *v = static_cast<T>(LoadLe(bytes_.data() + pos_, n));
    pos_ += static_cast<std::size_t>(n);
    return true;
  }
  Bytes bytes_;
  std::size_t pos_ = 0;
};

/// One record in a byte range: where it starts, its opcode and its content.
struct RecordView {
  std::uint64_t offset = 0;  ///< of the opcode, absolute in the file (or the chunk)
  std::uint8_t opcode = 0;
  Bytes content;
  std::uint64_t size() const { return kRecordPrefixSize + content.size(); }
};

enum class NextRecord {
  kOk,
  kEnd,         ///< exactly at the end of the range
  kIncomplete,  ///< the prefix or the declared content runs past the end of the range
};

/// Reads the record at `*offset` in `range` (offsets are relative to `range`, reported in
/// RecordView as `base + offset`) and advances `*offset` past it on kOk.
NextRecord ReadRecord(Bytes range, std::uint64_t base, std::uint64_t* offset, RecordView* record);

}  // namespace triprtd::mcap::internal
