#pragma once
/// One pass over an MCAP data section, shared by Reader::ForEachMessage and the summary-less
/// Reader::ReadInfo: it validates every record (framing, chunk sizes and CRCs, the data-section
/// CRC at DataEnd, Schema/Channel definitions before use) and reports what it finds, in file
/// order, to a visitor.

#include <cstdint>
#include <string_view>

#include "records_internal.h"
#include "triprtd/common/result.h"
#include "triprtd/mcap/mcap.h"

namespace triprtd::mcap::internal {

/// The bytes to scan: records from `begin` to `end` of `file` (absolute offsets).
struct DataSection {
  std::string_view name;  ///< the file, for error messages
  Bytes file;
  std::uint64_t begin = 0;  ///< just after the Header record
  std::uint64_t end = 0;
  /// A finished file: the records must include a DataEnd (the scan stops there).
  bool require_data_end = false;
  /// A file with a summary: DataEnd must end exactly at `end` (= Footer.summary_start).
  bool data_end_at_end = false;
};

class DataVisitor {
 public:
  virtual ~DataVisitor() = default;
  /// The first definition of each schema id (non-zero) and channel id; repeats must match it.
  /// `offset`: the record's, or the chunk's that holds it.
  virtual void OnSchema(const Schema& /*schema*/, std::uint64_t /*offset*/) {}
  virtual void OnChannel(const Channel& /*channel*/, std::uint64_t /*offset*/) {}
  /// Every Message, in file order, with its channel and schema (nullptr for schema id 0). The
  /// payload view is valid only during the call. Returns false to stop the scan.
  virtual bool OnMessage(const Channel& channel, const Schema* schema,
                         const MessageView& message) = 0;
  /// Each Chunk, once the MessageIndex records right after it have been counted.
  virtual void OnChunk(const ChunkIndexEntry& /*chunk*/) {}
  virtual void OnMetadata(const Metadata& /*metadata*/) {}
  /// Each Attachment (its CRC checked when non-zero), without its bytes.
  virtual void OnAttachment(const AttachmentInfo& /*attachment*/) {}
};

/// The Attachment record `rec`'s summary, its CRC checked when non-zero (the Error says what
/// was wrong, without location); with `view`, also its fields and bytes.
Result<AttachmentInfo> DecodeAttachmentAt(const RecordView& rec, AttachmentView* view = nullptr);

/// Scans `section`; fails at the first bad record with an Error naming the file, the byte offset
/// and the record.
Result<void> ScanDataSection(const DataSection& section, DataVisitor* visitor);

}  // namespace triprtd::mcap::internal
