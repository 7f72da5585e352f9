#include "records_internal.h"

#include "compression_internal.h"

namespace triprtd::mcap::internal {

std::uint64_t EncodeHeader(const HeaderRecord& header, ByteWriter* out) {
  const std::size_t begin = out->BeginRecord(Op::kHeader);
  out->String(header.profile);
  out->String(header.library);
  return out->EndRecord(begin);
}

std::uint64_t EncodeSchema(const Schema& schema, ByteWriter* out) {
  const std::size_t begin = out->BeginRecord(Op::kSchema);
  out->U16(schema.id);
  out->String(schema.name);
  out->String(schema.encoding);
  out->String(schema.data);  // uint32 length-prefixed bytes: the same layout as a String
  return out->EndRecord(begin);
}

std::uint64_t EncodeChannel(const Channel& channel, ByteWriter* out) {
  const std::size_t begin = out->BeginRecord(Op::kChannel);
  out->U16(channel.id);
  out->U16(channel.schema_id);
  out->String(channel.topic);
  out->String(channel.message_encoding);
  out->StringMap(channel.metadata);
  return out->EndRecord(begin);
}

std::uint64_t EncodeMessage(const Message& message, ByteWriter* out) {
  const std::size_t begin = out->BeginRecord(Op::kMessage);
  out->U16(message.channel_id);
  out->U32(message.sequence);
  out->U64(message.log_time_ns);
  out->U64(message.publish_time_ns);
  out->Raw(Bytes(message.data));
  return out->EndRecord(begin);
}

std::uint64_t EncodeChunkPrefix(const ChunkRecord& chunk, std::uint64_t records_size,
                                ByteWriter* out) {
  const std::size_t begin = out->size();
  out->U8(static_cast<std::uint8_t>(Op::kChunk));
  const std::uint64_t content = 8 + 8 + 8 + 4 + 4 + chunk.compression.size() + 8 + records_size;
  out->U64(content);
  out->U64(chunk.message_start_time_ns);
  out->U64(chunk.message_end_time_ns);
  out->U64(chunk.uncompressed_size);
  out->U32(chunk.uncompressed_crc);
  out->String(chunk.compression);
  out->U64(records_size);
  return out->size() - begin;
}

std::uint64_t EncodeMessageIndex(std::uint16_t channel_id, const MessageIndexEntries& entries,
                                 ByteWriter* out) {
  const std::size_t begin = out->BeginRecord(Op::kMessageIndex);
  out->U16(channel_id);
  // Array<Tuple<Timestamp, uint64>>: uint32 byte length, then 16 bytes per entry. A chunk's
  // uncompressed records are far below 4 GiB / 16 entries in practice; the writer checks.
  out->U32(static_cast<std::uint32_t>(entries.size() * 16));
  for (const auto& [log_time, offset] : entries) {
    out->U64(log_time);
    out->U64(offset);
  }
  return out->EndRecord(begin);
}

std::uint64_t EncodeChunkIndex(const ChunkIndexRecord& index, ByteWriter* out) {
  const std::size_t begin = out->BeginRecord(Op::kChunkIndex);
  const ChunkIndexEntry& e = index.entry;
  out->U64(e.message_start_time_ns);
  out->U64(e.message_end_time_ns);
  out->U64(e.chunk_start_offset);
  out->U64(e.chunk_length);
  out->U16U64Map(index.message_index_offsets);
  out->U64(e.message_index_length);
  out->String(e.compression);
  out->U64(e.compressed_size);
  out->U64(e.uncompressed_size);
  return out->EndRecord(begin);
}

std::uint64_t EncodeStatistics(const Statistics& s, ByteWriter* out) {
  const std::size_t begin = out->BeginRecord(Op::kStatistics);
  out->U64(s.message_count);
  out->U16(s.schema_count);
  out->U32(s.channel_count);
  out->U32(s.attachment_count);
  out->U32(s.metadata_count);
  out->U32(s.chunk_count);
  out->U64(s.message_start_time_ns);
  out->U64(s.message_end_time_ns);
  out->U16U64Map(s.channel_message_counts);
  return out->EndRecord(begin);
}

std::uint64_t EncodeMetadata(const Metadata& metadata, ByteWriter* out) {
  const std::size_t begin = out->BeginRecord(Op::kMetadata);
  out->String(metadata.name);
  out->StringMap(metadata.entries);
  return out->EndRecord(begin);
}

std::uint64_t EncodeMetadataIndex(const MetadataIndexRecord& index, ByteWriter* out) {
  const std::size_t begin = out->BeginRecord(Op::kMetadataIndex);
  out->U64(index.offset);
  out->U64(index.length);
  out->String(index.name);
  return out->EndRecord(begin);
}

std::uint64_t EncodeAttachment(const Attachment& a, ByteWriter* out) {
  const std::size_t begin = out->BeginRecord(Op::kAttachment);
  out->U64(a.log_time_ns);
  out->U64(a.create_time_ns);
  out->String(a.name);
  out->String(a.media_type);
  out->U64(a.data.size());
  out->Raw(Bytes(a.data));
  out->U32(Crc32(out->Since(begin + kRecordPrefixSize)));
  return out->EndRecord(begin);
}

std::uint64_t EncodeAttachmentIndex(const AttachmentInfo& index, ByteWriter* out) {
  const std::size_t begin = out->BeginRecord(Op::kAttachmentIndex);
  out->U64(index.offset);
  out->U64(index.length);
  out->U64(index.log_time_ns);
  out->U64(index.create_time_ns);
  out->U64(index.data_size);
  out->String(index.name);
  out->String(index.media_type);
  return out->EndRecord(begin);
}

std::uint64_t EncodeSummaryOffset(const SummaryOffsetRecord& offset, ByteWriter* out) {
  const std::size_t begin = out->BeginRecord(Op::kSummaryOffset);
  out->U8(offset.group_opcode);
  out->U64(offset.group_start);
  out->U64(offset.group_length);
  return out->EndRecord(begin);
}

std::uint64_t EncodeDataEnd(std::uint32_t data_section_crc, ByteWriter* out) {
  const std::size_t begin = out->BeginRecord(Op::kDataEnd);
  out->U32(data_section_crc);
  return out->EndRecord(begin);
}

std::uint64_t EncodeFooter(const FooterRecord& footer, ByteWriter* out) {
  const std::size_t begin = out->BeginRecord(Op::kFooter);
  out->U64(footer.summary_start);
  out->U64(footer.summary_offset_start);
  out->U32(footer.summary_crc);
  return out->EndRecord(begin);
}

const char* DecodeHeader(Bytes content, HeaderRecord* out) {
  ByteReader r(content);
  if (!r.String(&out->profile)) return "profile";
  if (!r.String(&out->library)) return "library";
  return nullptr;
}

const char* DecodeSchema(Bytes content, Schema* out) {
  ByteReader r(content);
  if (!r.U16(&out->id)) return "id";
  if (!r.String(&out->name)) return "name";
  if (!r.String(&out->encoding)) return "encoding";
  if (!r.String(&out->data)) return "data";
  return nullptr;
}

const char* DecodeChannel(Bytes content, Channel* out) {
  ByteReader r(content);
  if (!r.U16(&out->id)) return "id";
  if (!r.U16(&out->schema_id)) return "schema_id";
  if (!r.String(&out->topic)) return "topic";
  if (!r.String(&out->message_encoding)) return "message_encoding";
  if (!r.StringMap(&out->metadata)) return "metadata";
  return nullptr;
}

const char* DecodeMessage(Bytes content, MessageView* out) {
  // Message records are never extended (spec "Records"): the payload is the rest.
  ByteReader r(content);
  if (!r.U16(&out->channel_id)) return "channel_id";
  if (!r.U32(&out->sequence)) return "sequence";
  if (!r.U64(&out->log_time_ns)) return "log_time";
  if (!r.U64(&out->publish_time_ns)) return "publish_time";
  r.Take(r.remaining(), &out->data);
  return nullptr;
}

const char* DecodeChunk(Bytes content, ChunkRecord* out) {
  ByteReader r(content);
  std::uint64_t records_size = 0;
  if (!r.U64(&out->message_start_time_ns)) return "message_start_time";
  if (!r.U64(&out->message_end_time_ns)) return "message_end_time";
  if (!r.U64(&out->uncompressed_size)) return "uncompressed_size";
  if (!r.U32(&out->uncompressed_crc)) return "uncompressed_crc";
  if (!r.String(&out->compression)) return "compression";
  if (!r.U64(&records_size) || !r.Take(records_size, &out->records)) return "records";
  return nullptr;
}

const char* DecodeChunkIndex(Bytes content, ChunkIndexRecord* out) {
  ByteReader r(content);
  ChunkIndexEntry& e = out->entry;
  if (!r.U64(&e.message_start_time_ns)) return "message_start_time";
  if (!r.U64(&e.message_end_time_ns)) return "message_end_time";
  if (!r.U64(&e.chunk_start_offset)) return "chunk_start_offset";
  if (!r.U64(&e.chunk_length)) return "chunk_length";
  if (!r.U16U64Map(&out->message_index_offsets)) return "message_index_offsets";
  if (!r.U64(&e.message_index_length)) return "message_index_length";
  if (!r.String(&e.compression)) return "compression";
  if (!r.U64(&e.compressed_size)) return "compressed_size";
  if (!r.U64(&e.uncompressed_size)) return "uncompressed_size";
  return nullptr;
}

const char* DecodeStatistics(Bytes content, Statistics* out) {
  ByteReader r(content);
  if (!r.U64(&out->message_count)) return "message_count";
  if (!r.U16(&out->schema_count)) return "schema_count";
  if (!r.U32(&out->channel_count)) return "channel_count";
  if (!r.U32(&out->attachment_count)) return "attachment_count";
  if (!r.U32(&out->metadata_count)) return "metadata_count";
  if (!r.U32(&out->chunk_count)) return "chunk_count";
  if (!r.U64(&out->message_start_time_ns)) return "message_start_time";
  if (!r.U64(&out->message_end_time_ns)) return "message_end_time";
  if (!r.U16U64Map(&out->channel_message_counts)) return "channel_message_counts";
  return nullptr;
}

const char* DecodeAttachment(Bytes content, AttachmentView* out) {
  ByteReader r(content);
  if (!r.U64(&out->log_time_ns)) return "log_time";
  if (!r.U64(&out->create_time_ns)) return "create_time";
  if (!r.String(&out->name)) return "name";
  if (!r.String(&out->media_type)) return "media_type";
  std::uint64_t size = 0;
  if (!r.U64(&size) || !r.Take(size, &out->data)) return "data";
  out->crc_covered = r.offset();
  if (!r.U32(&out->crc)) return "crc";
  return nullptr;
}

const char* DecodeAttachmentIndex(Bytes content, AttachmentInfo* out) {
  ByteReader r(content);
  if (!r.U64(&out->offset)) return "offset";
  if (!r.U64(&out->length)) return "length";
  if (!r.U64(&out->log_time_ns)) return "log_time";
  if (!r.U64(&out->create_time_ns)) return "create_time";
  if (!r.U64(&out->data_size)) return "data_size";
  if (!r.String(&out->name)) return "name";
  if (!r.String(&out->media_type)) return "media_type";
  return nullptr;
}

const char* DecodeMetadata(Bytes content, Metadata* out) {
  ByteReader r(content);
  if (!r.String(&out->name)) return "name";
  if (!r.StringMap(&out->entries)) return "metadata";
  return nullptr;
}

const char* DecodeMetadataIndex(Bytes content, MetadataIndexRecord* out) {
  ByteReader r(content);
  if (!r.U64(&out->offset)) return "offset";
  if (!r.U64(&out->length)) return "length";
  if (!r.String(&out->name)) return "name";
  return nullptr;
}

const char* DecodeSummaryOffset(Bytes content, SummaryOffsetRecord* out) {
  ByteReader r(content);
  if (!r.U8(&out->group_opcode)) return "group_opcode";
  if (!r.U64(&out->group_start)) return "group_start";
  if (!r.U64(&out->group_length)) return "group_length";
  return nullptr;
}

const char* DecodeDataEnd(Bytes content, std::uint32_t* data_section_crc) {
  ByteReader r(content);
  if (!r.U32(data_section_crc)) return "data_section_crc";
  return nullptr;
}

const char* DecodeFooter(Bytes content, FooterRecord* out) {
  ByteReader r(content);
  if (!r.U64(&out->summary_start)) return "summary_start";
  if (!r.U64(&out->summary_offset_start)) return "summary_offset_start";
  if (!r.U32(&out->summary_crc)) return "summary_crc";
  return nullptr;
}

}  // namespace triprtd::mcap::internal
