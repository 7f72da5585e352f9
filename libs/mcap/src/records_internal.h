#pragma once
/// MCAP record layouts (spec "Records"), encoded to and decoded from record content bytes.
/// Encoders append a whole record (opcode, length, content); decoders take the content of one
/// record and return nullptr, or the name of the first field that does not fit in it.
/// Decoders accept extra trailing bytes: records may be extended with new fields at the end
/// (spec "Records": readers ignore unknown fields).

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "encoding_internal.h"
#include "triprtd/mcap/mcap.h"

namespace triprtd::mcap::internal {

struct HeaderRecord {
  std::string profile;
  std::string library;
};

/// A Message with its payload viewed in place (no copy while scanning).
struct MessageView {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0;
  std::uint64_t publish_time_ns = 0;
  Bytes data;
};

struct ChunkRecord {
  std::uint64_t message_start_time_ns = 0;
  std::uint64_t message_end_time_ns = 0;
  std::uint64_t uncompressed_size = 0;
  std::uint32_t uncompressed_crc = 0;
  std::string compression;
  Bytes records;  ///< compressed as `compression` says
};

struct ChunkIndexRecord {
  ChunkIndexEntry entry;
  /// channel id -> absolute file offset of that channel's MessageIndex after the chunk.
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;
};

struct MetadataIndexRecord {
  std::uint64_t offset = 0;  ///< of the Metadata record's opcode
  std::uint64_t length = 0;  ///< the whole record, prefix included
  std::string name;
};

struct SummaryOffsetRecord {
  std::uint8_t group_opcode = 0;
  std::uint64_t group_start = 0;
  std::uint64_t group_length = 0;
};

struct FooterRecord {
  std::uint64_t summary_start = 0;
  std::uint64_t summary_offset_start = 0;
  std::uint32_t summary_crc = 0;
};

using MessageIndexEntries = std::vector<std::pair<std::uint64_t, std::uint64_t>>;

// Encoders: each returns the size of the whole record written.
std::uint64_t EncodeHeader(const HeaderRecord& header, ByteWriter* out);
std::uint64_t EncodeSchema(const Schema& schema, ByteWriter* out);
std::uint64_t EncodeChannel(const Channel& channel, ByteWriter* out);
std::uint64_t EncodeMessage(const Message& message, ByteWriter* out);
/// The Chunk record up to and including the records length; the `records_size` bytes of
/// (compressed) records follow it in the file. `chunk.records` is ignored.
std::uint64_t EncodeChunkPrefix(const ChunkRecord& chunk, std::uint64_t records_size,
                                ByteWriter* out);
std::uint64_t EncodeMessageIndex(std::uint16_t channel_id, const MessageIndexEntries& entries,
                                 ByteWriter* out);
std::uint64_t EncodeChunkIndex(const ChunkIndexRecord& index, ByteWriter* out);
std::uint64_t EncodeStatistics(const Statistics& statistics, ByteWriter* out);
std::uint64_t EncodeMetadata(const Metadata& metadata, ByteWriter* out);
std::uint64_t EncodeMetadataIndex(const MetadataIndexRecord& index, ByteWriter* out);
std::uint64_t EncodeSummaryOffset(const SummaryOffsetRecord& offset, ByteWriter* out);
/// With its CRC-32 of every field before the crc field.
std::uint64_t EncodeAttachment(const Attachment& attachment, ByteWriter* out);
std::uint64_t EncodeAttachmentIndex(const AttachmentInfo& index, ByteWriter* out);
std::uint64_t EncodeDataEnd(std::uint32_t data_section_crc, ByteWriter* out);
std::uint64_t EncodeFooter(const FooterRecord& footer, ByteWriter* out);

// Decoders: nullptr on success, else the name of the field that runs past the content.
const char* DecodeHeader(Bytes content, HeaderRecord* out);
const char* DecodeSchema(Bytes content, Schema* out);
const char* DecodeChannel(Bytes content, Channel* out);
const char* DecodeMessage(Bytes content, MessageView* out);
const char* DecodeChunk(Bytes content, ChunkRecord* out);
const char* DecodeChunkIndex(Bytes content, ChunkIndexRecord* out);
const char* DecodeStatistics(Bytes content, Statistics* out);
const char* DecodeMetadata(Bytes content, Metadata* out);
const char* DecodeMetadataIndex(Bytes content, MetadataIndexRecord* out);
const char* DecodeSummaryOffset(Bytes content, SummaryOffsetRecord* out);
/// An Attachment's fields; `data` is a view into `content`, `*crc_covered` the number of content
/// bytes its crc covers.
struct AttachmentView {
  std::uint64_t log_time_ns = 0, create_time_ns = 0;
  std::string name, media_type;
  Bytes data;
  std::uint32_t crc = 0;
  std::uint64_t crc_covered = 0;
};
const char* DecodeAttachment(Bytes content, AttachmentView* out);
/// offset, length, log_time, create_time, data_size, name, media_type.
const char* DecodeAttachmentIndex(Bytes content, AttachmentInfo* out);
const char* DecodeDataEnd(Bytes content, std::uint32_t* data_section_crc);
const char* DecodeFooter(Bytes content, FooterRecord* out);

}  // namespace triprtd::mcap::internal
