#include <map>
#include <optional>
#include <sstream>
#include <vector>

#include "compression_internal.h"
#include "data_scan_internal.h"

namespace triprtd::mcap::internal {
namespace {

std::string Hex32(std::uint32_t v) {
  std::ostringstream s;
  s << "0x" << std::hex << v;
  return s.str();
}

class Scanner {
 public:
  Scanner(const DataSection& section, DataVisitor* visitor) : d_(section), visitor_(visitor) {}

  Result<void> Run() {
    const Bytes range = d_.file.subspan(d_.begin, d_.end - d_.begin);
    std::uint64_t pos = 0;
    RecordView rec;
    for (;;) {
      const std::uint64_t at = d_.begin + pos;
      const NextRecord next = ReadRecord(range, d_.begin, &pos, &rec);
      if (next == NextRecord::kEnd) break;
      if (next == NextRecord::kIncomplete) {
        std::ostringstream msg;
        msg << "record";
        if (d_.end - at >= 1) msg << " (" << OpName(d_.file[at]) << ")";
        msg << " runs past the end of the data section at offset " << d_.end;
        return Err(at, msg.str());
      }
      if (pending_chunk_ && rec.opcode != static_cast<std::uint8_t>(Op::kMessageIndex)) {
        FinishChunk();
      }
      switch (static_cast<Op>(rec.opcode)) {
        case Op::kSchema:
          if (auto ok = OnSchema(rec, nullptr); !ok) return ok;
          break;
        case Op::kChannel:
          if (auto ok = OnChannel(rec, nullptr); !ok) return ok;
          break;
        case Op::kMessage:
          if (auto ok = OnMessage(rec, nullptr); !ok || stopped_) return ok;
          break;
        case Op::kChunk:
          if (auto ok = OnChunk(rec); !ok || stopped_) return ok;
          break;
        case Op::kMessageIndex:
          // Only indexing data: the scan reads every message anyway. It counts towards the
          // chunk's message_index_length when it follows a chunk.
          if (pending_chunk_) pending_chunk_->message_index_length += rec.size();
          break;
        case Op::kMetadata: {
          Metadata metadata;
          if (const char* field = DecodeMetadata(rec.content, &metadata)) {
            return Err(rec.offset,
                       std::string("Metadata: field ") + field + " runs past the record");
          }
          visitor_->OnMetadata(metadata);
          break;
        }
        case Op::kAttachment:
          if (auto ok = OnAttachment(rec); !ok) return ok;
          break;
        case Op::kDataEnd: return OnDataEnd(rec, pos);
        case Op::kHeader:
        case Op::kFooter:
        case Op::kChunkIndex:
        case Op::kAttachmentIndex:
        case Op::kStatistics:
        case Op::kMetadataIndex:
        case Op::kSummaryOffset:
          return Err(rec.offset, OpName(rec.opcode) + " record is not allowed in the data section");
        default:
          break;  // unknown opcodes are skipped (spec "Records": reserved and extension ranges)
      }
    }
    if (pending_chunk_) FinishChunk();
    if (d_.require_data_end) {
      return Err(d_.end, "the data section ends without a DataEnd record");
    }
    return {};
  }

 private:
  struct ChannelEntry {
    Channel channel;
    const Schema* schema = nullptr;
  };

  std::unexpected<Error> Err(std::uint64_t offset, const std::string& what) const {
    std::ostringstream msg;
    msg << d_.name << ": offset " << offset << ": " << what;
    return Fail(msg.str());
  }

  /// Where a record is: in the file, or at `inner` in the records of the chunk at `chunk`.
  struct Where {
    std::uint64_t chunk = 0;
    std::uint64_t inner = 0;
  };
  std::unexpected<Error> ErrAt(const RecordView& rec, const Where* in_chunk,
                               const std::string& what) const {
    if (in_chunk == nullptr) return Err(rec.offset, OpName(rec.opcode) + ": " + what);
    std::ostringstream msg;
    msg << "Chunk: " << OpName(rec.opcode) << " at offset " << in_chunk->inner
        << " of its uncompressed records: " << what;
    return Err(in_chunk->chunk, msg.str());
  }

  Result<void> OnSchema(const RecordView& rec, const Where* in_chunk) {
    Schema schema;
    if (const char* field = DecodeSchema(rec.content, &schema)) {
      return ErrAt(rec, in_chunk, std::string("field ") + field + " runs past the record");
    }
    if (schema.id == 0) return {};  // invalid, ignored by readers (spec "Schema")
    auto [it, inserted] = schemas_.emplace(schema.id, schema);
    if (!inserted && !(it->second == schema)) {
      return ErrAt(
          rec, in_chunk,
          "schema id " + std::to_string(schema.id) + " is redefined with different content");
    }
    if (inserted)
      visitor_->OnSchema(it->second, in_chunk != nullptr ? in_chunk->chunk : rec.offset);
    return {};
  }

  Result<void> OnChannel(const RecordView& rec, const Where* in_chunk) {
    ChannelEntry entry;
    if (const char* field = DecodeChannel(rec.content, &entry.channel)) {
      return ErrAt(rec, in_chunk, std::string("field ") + field + " runs past the record");
    }
    const Channel& c = entry.channel;
    if (c.schema_id != 0) {
      auto schema = schemas_.find(c.schema_id);
      if (schema == schemas_.end()) {
        return ErrAt(rec, in_chunk,
                     "channel " + std::to_string(c.id) + " (" + c.topic + ") uses schema id " +
                         std::to_string(c.schema_id) + ", which is not defined before it");
      }
      entry.schema = &schema->second;
    }
    auto [it, inserted] = channels_.emplace(c.id, entry);
    if (!inserted && !(it->second.channel == c)) {
      return ErrAt(rec, in_chunk,
                   "channel id " + std::to_string(c.id) + " is redefined with different content");
    }
    if (inserted)
      visitor_->OnChannel(it->second.channel, in_chunk != nullptr ? in_chunk->chunk : rec.offset);
    return {};
  }

  Result<void> OnMessage(const RecordView& rec, const Where* in_chunk) {
    MessageView message;
    if (const char* field = DecodeMessage(rec.content, &message)) {
      return ErrAt(rec, in_chunk, std::string("field ") + field + " runs past the record");
    }
    auto it = channels_.find(message.channel_id);
    if (it == channels_.end()) {
      return ErrAt(rec, in_chunk,
                   "channel id " + std::to_string(message.channel_id) +
                       " is not defined before the message");
    }
    if (!visitor_->OnMessage(it->second.channel, it->second.schema, message)) stopped_ = true;
    return {};
  }

  Result<void> OnAttachment(const RecordView& rec) {
    Result<AttachmentInfo> info = DecodeAttachmentAt(rec);
    if (!info) return Err(rec.offset, info.error().message);
    visitor_->OnAttachment(*info);
    return {};
  }

  Result<void> OnChunk(const RecordView& rec) {
    ChunkRecord chunk;
    if (const char* field = DecodeChunk(rec.content, &chunk)) {
      return Err(rec.offset, std::string("Chunk: field ") + field + " runs past the record");
    }
    Bytes records = chunk.records;
    if (chunk.compression.empty()) {
      if (chunk.records.size() != chunk.uncompressed_size) {
        return Err(rec.offset, "Chunk: uncompressed records are " +
                                   std::to_string(chunk.records.size()) +
                                   " bytes but uncompressed_size is " +
                                   std::to_string(chunk.uncompressed_size));
      }
    } else if (chunk.compression == "zstd" || chunk.compression == "lz4") {
      const auto decompress = chunk.compression == "zstd" ? DecompressZstd : DecompressLz4;
      if (auto ok = decompress(chunk.records, chunk.uncompressed_size, &decompressed_); !ok) {
        return Err(rec.offset, "Chunk: " + ok.error().message);
      }
      records = decompressed_;
    } else {
      return Err(rec.offset, "Chunk: unsupported compression '" + chunk.compression + "'");
    }
    if (chunk.uncompressed_crc != 0) {
      const std::uint32_t crc = Crc32(records);
      if (crc != chunk.uncompressed_crc) {
        return Err(rec.offset, "Chunk: CRC mismatch: uncompressed_crc is " +
                                   Hex32(chunk.uncompressed_crc) + " but the records hash to " +
                                   Hex32(crc));
      }
    }

    std::uint64_t pos = 0;
    RecordView inner;
    for (;;) {
      Where where{rec.offset, pos};
      const NextRecord next = ReadRecord(records, 0, &pos, &inner);
      if (next == NextRecord::kEnd) break;
      if (next == NextRecord::kIncomplete) {
        std::ostringstream msg;
        msg << "Chunk: the record at offset " << where.inner
            << " of its uncompressed records runs past their end (" << records.size() << " bytes)";
        return Err(rec.offset, msg.str());
      }
      switch (static_cast<Op>(inner.opcode)) {
        case Op::kSchema:
          if (auto ok = OnSchema(inner, &where); !ok) return ok;
          break;
        case Op::kChannel:
          if (auto ok = OnChannel(inner, &where); !ok) return ok;
          break;
        case Op::kMessage:
          if (auto ok = OnMessage(inner, &where); !ok || stopped_) return ok;
          break;
        case Op::kHeader:
        case Op::kFooter:
        case Op::kChunk:
        case Op::kMessageIndex:
        case Op::kChunkIndex:
        case Op::kAttachment:
        case Op::kAttachmentIndex:
        case Op::kStatistics:
        case Op::kMetadata:
        case Op::kMetadataIndex:
        case Op::kSummaryOffset:
        case Op::kDataEnd: return ErrAt(inner, &where, "record is not allowed inside a chunk");
        default: break;  // unknown opcode: skipped
      }
    }

    ChunkIndexEntry entry;
    entry.message_start_time_ns = chunk.message_start_time_ns;
    entry.message_end_time_ns = chunk.message_end_time_ns;
    entry.chunk_start_offset = rec.offset;
    entry.chunk_length = rec.size();
    entry.compression = chunk.compression;
    entry.compressed_size = chunk.records.size();
    entry.uncompressed_size = chunk.uncompressed_size;
    pending_chunk_ = std::move(entry);
    return {};
  }

  void FinishChunk() {
    if (!pending_chunk_) return;  // every caller checks first; nothing to finish otherwise
    visitor_->OnChunk(*pending_chunk_);
    pending_chunk_.reset();
  }

  Result<void> OnDataEnd(const RecordView& rec, std::uint64_t pos) {
    std::uint32_t stored = 0;
    if (const char* field = DecodeDataEnd(rec.content, &stored)) {
      return Err(rec.offset, std::string("DataEnd: field ") + field + " runs past the record");
    }
    if (pending_chunk_) FinishChunk();
    // data_section_crc: every byte before the DataEnd record, from the leading magic on.
    if (stored != 0) {
      const std::uint32_t crc = Crc32(d_.file.first(rec.offset));
      if (crc != stored) {
        return Err(rec.offset, "DataEnd: data section CRC mismatch: data_section_crc is " +
                                   Hex32(stored) + " but bytes 0.." + std::to_string(rec.offset) +
                                   " hash to " + Hex32(crc));
      }
    }
    if (d_.data_end_at_end && d_.begin + pos != d_.end) {
      return Err(rec.offset, "DataEnd ends at offset " + std::to_string(d_.begin + pos) +
                                 " but the Footer says the summary starts at " +
                                 std::to_string(d_.end));
    }
    return {};
  }

  const DataSection& d_;
  DataVisitor* visitor_;
  std::map<std::uint16_t, Schema> schemas_;
  std::map<std::uint16_t, ChannelEntry> channels_;
  std::optional<ChunkIndexEntry> pending_chunk_;
  std::vector<std::uint8_t> decompressed_;
  bool stopped_ = false;
};

}  // namespace

Result<AttachmentInfo> DecodeAttachmentAt(const RecordView& rec, AttachmentView* view) {
  AttachmentView local;
  AttachmentView& a = view != nullptr ? *view : local;
  if (const char* field = DecodeAttachment(rec.content, &a)) {
    return Fail(std::string("Attachment: field ") + field + " runs past the record");
  }
  if (a.crc != 0) {
    const std::uint32_t crc = Crc32(rec.content.first(a.crc_covered));
    if (crc != a.crc) {
      return Fail("Attachment '" + a.name + "': CRC mismatch: crc is " + Hex32(a.crc) +
                  " but the record hashes to " + Hex32(crc));
    }
  }
  return AttachmentInfo{rec.offset,    rec.size(), a.log_time_ns, a.create_time_ns,
                        a.data.size(), a.name,     a.media_type};
}

Result<void> ScanDataSection(const DataSection& section, DataVisitor* visitor) {
  Scanner scanner(section, visitor);
  return scanner.Run();
}

}  // namespace triprtd::mcap::internal
