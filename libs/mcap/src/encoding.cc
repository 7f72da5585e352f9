#include "encoding_internal.h"

#include <limits>

#include "triprtd/common/check.h"

namespace triprtd::mcap::internal {

std::string OpName(std::uint8_t opcode) {
  switch (static_cast<Op>(opcode)) {
    case Op::kHeader: return "Header";
    case Op::kFooter: return "Footer";
    case Op::kSchema: return "Schema";
    case Op::kChannel: return "Channel";
    case Op::kMessage: return "Message";
    case Op::kChunk: return "Chunk";
    case Op::kMessageIndex: return "MessageIndex";
    case Op::kChunkIndex: return "ChunkIndex";
    case Op::kAttachment: return "Attachment";
    case Op::kAttachmentIndex: return "AttachmentIndex";
    case Op::kStatistics: return "Statistics";
    case Op::kMetadata: return "Metadata";
    case Op::kMetadataIndex: return "MetadataIndex";
    case Op::kSummaryOffset: return "SummaryOffset";
    case Op::kDataEnd: return "DataEnd";
  }
  static constexpr char kHex[] = "0123456789abcdef";
  return std::string("opcode 0x") + kHex[opcode >> 4] + kHex[opcode & 0xF];
}

void ByteWriter::String(std::string_view s) {
  TRIPRTD_THROW_UNLESS(s.size() <= std::numeric_limits<std::uint32_t>::max(),
                       "MCAP string of " << s.size() << " bytes exceeds the uint32 length prefix");
  U32(static_cast<std::uint32_t>(s.size()));
  Raw(s);
}

void ByteWriter::StringMap(const std::map<std::string, std::string>& map) {
  const std::size_t length_at = out_->size();
  U32(0);
  for (const auto& [key, value] : map) {
    String(key);
    String(value);
  }
  const std::size_t length = out_->size() - length_at - 4;
  TRIPRTD_THROW_UNLESS(length <= std::numeric_limits<std::uint32_t>::max(),
                       "MCAP map of " << length << " bytes exceeds the uint32 length prefix");
  for (int i = 0; i < 4; ++i) (*out_)[length_at + i] = static_cast<std::uint8_t>(length >> (8 * i));
}

void ByteWriter::U16U64Map(const std::map<std::uint16_t, std::uint64_t>& map) {
  // Fixed-size entries: the byte length is known up front (65536 entries of 10 bytes fit).
  U32(static_cast<std::uint32_t>(map.size() * 10));
  for (const auto& [key, value] : map) {
    U16(key);
    U64(value);
  }
}

std::size_t ByteWriter::BeginRecord(Op op) {
  const std::size_t begin = out_->size();
  U8(static_cast<std::uint8_t>(op));
  U64(0);
  return begin;
}

std::uint64_t ByteWriter::EndRecord(std::size_t begin) {
  const std::uint64_t length = out_->size() - begin - kRecordPrefixSize;
  for (int i = 0; i < 8; ++i) (*out_)[begin + 1 + i] = static_cast<std::uint8_t>(length >> (8 * i));
  return out_->size() - begin;
}

bool ByteReader::Take(std::uint64_t n, Bytes* out) {
  if (n > remaining()) return false;
  *out = bytes_.subspan(pos_, static_cast<std::size_t>(n));
  pos_ += static_cast<std::size_t>(n);
  return true;
}

bool ByteReader::Prefixed(Bytes* out) {
  std::uint32_t length = 0;
  const std::size_t start = pos_;
  if (!U32(&length) || !Take(length, out)) {
    pos_ = start;
    return false;
  }
  return true;
}

bool ByteReader::String(std::string* s) {
  Bytes bytes;
  if (!Prefixed(&bytes)) return false;
  s->assign(bytes.begin(), bytes.end());
  return true;
}

bool ByteReader::StringMap(std::map<std::string, std::string>* map) {
  Bytes bytes;
  const std::size_t start = pos_;
  if (!Prefixed(&bytes)) return false;
  map->clear();
  ByteReader entries(bytes);
  while (entries.remaining() > 0) {
    std::string key;
    std::string value;
    // A duplicate key is malformed (spec "Map": indeterminate decoding); refuse it.
    if (!entries.String(&key) || !entries.String(&value) ||
        !map->emplace(std::move(key), std::move(value)).second) {
      pos_ = start;
      return false;
    }
  }
  return true;
}

bool ByteReader::U16U64Map(std::map<std::uint16_t, std::uint64_t>* map) {
  Bytes bytes;
  const std::size_t start = pos_;
  if (!Prefixed(&bytes)) return false;
  if (bytes.size() % 10 != 0) {  // entries of uint16 key + uint64 value
    pos_ = start;
    return false;
  }
  map->clear();
  for (std::size_t i = 0; i < bytes.size(); i += 10) {
    const auto key = static_cast<std::uint16_t>(LoadLe(bytes.data() + i, 2));
    if (!map->emplace(key, LoadLe(bytes.data() + i + 2, 8)).second) {
      pos_ = start;
      return false;
    }
  }
  return true;
}

NextRecord ReadRecord(Bytes range, std::uint64_t base, std::uint64_t* offset, RecordView* record) {
  if (*offset == range.size()) return NextRecord::kEnd;
  const std::uint64_t left = range.size() - *offset;
  if (left < kRecordPrefixSize) return NextRecord::kIncomplete;
  const std::uint8_t* p = range.data() + *offset;
  const std::uint64_t length = LoadLe(p + 1, 8);
  if (length > left - kRecordPrefixSize) return NextRecord::kIncomplete;
  record->offset = base + *offset;
  record->opcode = p[0];
  record->content = range.subspan(static_cast<std::size_t>(*offset + kRecordPrefixSize),
                                  static_cast<std::size_t>(length));
  *offset += kRecordPrefixSize + length;
  return NextRecord::kOk;
}

}  // namespace triprtd::mcap::internal
