// MCAP reader: framing (magic, Header, Footer), the summary section, and the data-section
// scan (data_scan.cc) behind ReadInfo and ForEachMessage.

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <map>
#include <optional>
#include <sstream>

#include "compression_internal.h"
#include "data_scan_internal.h"
#include "encoding_internal.h"
#include "records_internal.h"
#include "triprtd/common/check.h"
#include "triprtd/mcap/mcap.h"

namespace triprtd::mcap {

using internal::Bytes;
using internal::Op;
using internal::RecordView;

namespace {

/// A read-only mapping of a whole file (none for an empty one).
class MappedFile {
 public:
  MappedFile() = default;
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  ~MappedFile() {
    if (data_ != nullptr) ::munmap(data_, size_);
  }

  Result<void> Map(const std::filesystem::path& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return Fail(path.string() + ": cannot open: " + std::strerror(errno));
    struct stat st {};
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
      ::close(fd);
      return Fail(path.string() + ": not a regular file");
    }
    size_ = static_cast<std::size_t>(st.st_size);
    if (size_ > 0) {
      void* p = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd, 0);
      if (p == MAP_FAILED) {
        const int e = errno;
        ::close(fd);
        return Fail(path.string() + ": cannot map: " + std::strerror(e));
      }
      data_ = p;
      ::madvise(data_, size_, MADV_SEQUENTIAL);
    }
    ::close(fd);
    return {};
  }

  Bytes bytes() const { return Bytes(static_cast<const std::uint8_t*>(data_), data_ ? size_ : 0); }

 private:
  void* data_ = nullptr;
  std::size_t size_ = 0;
};

}  // namespace

struct Reader::State {
  std::string name;
  ReadOptions options;
  std::vector<std::uint8_t> owned;
  MappedFile mapped;
  Bytes bytes;

  internal::HeaderRecord header;
  internal::DataSection data;  // what ForEachMessage and a summary-less ReadInfo scan
  bool has_summary = false;
  std::uint64_t truncated_bytes = 0;

  // From the summary section, with where each schema and channel record is.
  std::vector<Schema> schemas;
  std::vector<Channel> channels;
  std::map<std::uint16_t, std::uint64_t> schema_offsets, channel_offsets;
  std::optional<Statistics> statistics;
  std::vector<ChunkIndexEntry> chunks;
  std::vector<internal::MetadataIndexRecord> metadata_indexes;
  std::vector<AttachmentInfo> attachment_indexes;

  std::unexpected<Error> Err(std::uint64_t offset, const std::string& what) const {
    return Fail(name + ": offset " + std::to_string(offset) + ": " + what);
  }
  Result<void> Frame();
  Result<void> FindTruncatedEnd(std::uint64_t begin);
  Result<void> ReadSummary(std::uint64_t footer_offset, const internal::FooterRecord& footer);
  Result<void> ReadSummaryRecord(const RecordView& rec, std::uint64_t summary_end);
  Result<Metadata> ReadMetadata(const internal::MetadataIndexRecord& index) const;
  // What the summary leaves out that the spec lets it leave out, given its own Statistics `st`.
  bool SummaryIncomplete(const Statistics& st) const;
  Result<void> MergeScanned(const Info& scanned,
                            const std::map<std::uint16_t, std::uint64_t>& scanned_schema_offsets,
                            const std::map<std::uint16_t, std::uint64_t>& scanned_channel_offsets,
                            Info* info) const;
  // `record` (a Schema or Channel at `offset`) appended to `records` unless one of its id is
  // there (true when appended); one of the same id that differs is refused naming both
  // offsets, the first from `first_offsets`.
  template <typename Record>
  Result<bool> KeepOnce(std::vector<Record>* records,
                        const std::map<std::uint16_t, std::uint64_t>& first_offsets,
                        const Record& record, std::uint64_t offset, const char* what) const {
    const auto seen = std::find_if(records->begin(), records->end(),
                                   [&](const Record& r) { return r.id == record.id; });
    if (seen == records->end()) {
      records->push_back(record);
      return true;
    }
    if (*seen == record) return false;
    return Err(offset, std::string(what) + " id " + std::to_string(record.id) +
                           " differs from its record at offset " +
                           std::to_string(first_offsets.at(record.id)));
  }
};

Result<void> Reader::State::Frame() {
  const Bytes b = bytes;
  const std::uint64_t size = b.size();
  constexpr std::uint64_t kMagicSize = internal::kMagic.size();
  if (size < kMagicSize ||
      !std::equal(internal::kMagic.begin(), internal::kMagic.end(), b.begin())) {
    const bool prefix =
        size < kMagicSize && std::equal(b.begin(), b.end(), internal::kMagic.begin());
    return Fail(name + (prefix ? ": truncated: " + std::to_string(size) +
                                     " bytes, shorter than the MCAP magic"
                               : ": not an MCAP file (no \\x89MCAP0\\r\\n magic at offset 0)"));
  }
  std::uint64_t pos = kMagicSize;
  RecordView rec;
  if (internal::ReadRecord(b, 0, &pos, &rec) != internal::NextRecord::kOk) {
    return Err(kMagicSize, "truncated: the Header record is incomplete (file size " +
                               std::to_string(size) + ")");
  }
  if (rec.opcode != static_cast<std::uint8_t>(Op::kHeader)) {
    return Err(kMagicSize, "expected a Header record, found " + internal::OpName(rec.opcode));
  }
  if (const char* field = internal::DecodeHeader(rec.content, &header)) {
    return Err(kMagicSize, std::string("Header: field ") + field + " runs past the record");
  }
  data.name = name;
  data.file = b;
  data.begin = pos;

  const std::uint64_t footer_offset =
      size >= internal::kFooterAndMagicSize ? size - internal::kFooterAndMagicSize : 0;
  const bool framed =
      size >= pos + internal::kFooterAndMagicSize &&
      std::equal(internal::kMagic.begin(), internal::kMagic.end(), b.end() - kMagicSize) &&
      b[footer_offset] == static_cast<std::uint8_t>(Op::kFooter) &&
      internal::LoadLe(b.data() + footer_offset + 1, 8) == internal::kFooterContentSize;
  if (!framed) {
    if (options.allow_truncated) return FindTruncatedEnd(pos);
    return Fail(
        name + ": truncated: no Footer record and trailing magic at the end (file size " +
        std::to_string(size) +
        "); the writer did not finish it (a .part file?). Its complete records can still be "
        "read (triprtd_replay info --allow-truncated; ReadOptions::allow_truncated)");
  }

  internal::FooterRecord footer;
  internal::DecodeFooter(
      b.subspan(footer_offset + internal::kRecordPrefixSize, internal::kFooterContentSize),
      &footer);
  data.require_data_end = true;
  if (footer.summary_start == 0) {
    data.end = footer_offset;  // no summary: the data section runs up to the Footer
    return {};
  }
  return ReadSummary(footer_offset, footer);
}

Result<void> Reader::State::FindTruncatedEnd(std::uint64_t begin) {
  // Walk the record framing to the first record that is cut off (or to DataEnd, after which
  // there are no more data records); what follows is ignored.
  std::uint64_t pos = begin;
  RecordView rec;
  while (internal::ReadRecord(bytes, 0, &pos, &rec) == internal::NextRecord::kOk) {
    if (rec.opcode == static_cast<std::uint8_t>(Op::kDataEnd)) break;
    if (rec.opcode == static_cast<std::uint8_t>(Op::kFooter)) {
      pos = rec.offset;
      break;
    }
  }
  data.end = pos;
  data.require_data_end = false;
  truncated_bytes = bytes.size() - pos;
  return {};
}

Result<void> Reader::State::ReadSummary(std::uint64_t footer_offset,
                                        const internal::FooterRecord& footer) {
  if (footer.summary_start < data.begin || footer.summary_start > footer_offset) {
    return Err(footer_offset, "Footer: summary_start " + std::to_string(footer.summary_start) +
                                  " is outside " + std::to_string(data.begin) + ".." +
                                  std::to_string(footer_offset));
  }
  const std::uint64_t summary_end =
      footer.summary_offset_start != 0 ? footer.summary_offset_start : footer_offset;
  if (summary_end < footer.summary_start || summary_end > footer_offset) {
    return Err(footer_offset, "Footer: summary_offset_start " +
                                  std::to_string(footer.summary_offset_start) + " is outside " +
                                  std::to_string(footer.summary_start) + ".." +
                                  std::to_string(footer_offset));
  }
  if (footer.summary_crc != 0) {
    // From summary_start through the Footer's summary_offset_start field (spec "Footer").
    const std::uint64_t crc_end = footer_offset + internal::kRecordPrefixSize + 16;
    const std::uint32_t crc =
        internal::Crc32(bytes.subspan(footer.summary_start, crc_end - footer.summary_start));
    if (crc != footer.summary_crc) {
      std::ostringstream msg;
      msg << "Footer: summary CRC mismatch: summary_crc is 0x" << std::hex << footer.summary_crc
          << " but bytes " << std::dec << footer.summary_start << ".." << crc_end << " hash to 0x"
          << std::hex << crc;
      return Err(footer_offset, msg.str());
    }
  }
  data.end = footer.summary_start;
  data.data_end_at_end = true;
  has_summary = true;

  // Summary and summary offset sections: records exactly up to the Footer.
  const Bytes section = bytes.first(footer_offset);
  std::uint64_t pos = footer.summary_start;
  RecordView rec;
  for (;;) {
    const std::uint64_t at = pos;
    const auto next = internal::ReadRecord(section, 0, &pos, &rec);
    if (next == internal::NextRecord::kEnd) break;
    if (next == internal::NextRecord::kIncomplete) {
      return Err(at,
                 "summary record runs past the Footer at offset " + std::to_string(footer_offset));
    }
    if (rec.offset < summary_end && pos > summary_end) {
      return Err(at, internal::OpName(rec.opcode) + " record runs past summary_offset_start " +
                         std::to_string(summary_end));
    }
    if (auto ok = ReadSummaryRecord(rec, summary_end); !ok) return ok;
  }
  std::sort(schemas.begin(), schemas.end(), [](auto& a, auto& c) { return a.id < c.id; });
  std::sort(channels.begin(), channels.end(), [](auto& a, auto& c) { return a.id < c.id; });
  return {};
}

Result<void> Reader::State::ReadSummaryRecord(const RecordView& rec, std::uint64_t summary_end) {
  auto bad_field = [&](const char* field) {
    return Err(rec.offset,
               internal::OpName(rec.opcode) + ": field " + field + " runs past the record");
  };
  switch (static_cast<Op>(rec.opcode)) {
    case Op::kSchema: {
      Schema schema;
      if (const char* field = internal::DecodeSchema(rec.content, &schema)) return bad_field(field);
      if (schema.id == 0) return {};  // invalid, ignored by readers (spec "Schema")
      Result<bool> kept = KeepOnce(&schemas, schema_offsets, schema, rec.offset, "schema");
      if (!kept) return std::unexpected(kept.error());
      if (*kept) schema_offsets[schema.id] = rec.offset;
      return {};
    }
    case Op::kChannel: {
      Channel channel;
      if (const char* field = internal::DecodeChannel(rec.content, &channel))
        return bad_field(field);
      Result<bool> kept = KeepOnce(&channels, channel_offsets, channel, rec.offset, "channel");
      if (!kept) return std::unexpected(kept.error());
      if (*kept) channel_offsets[channel.id] = rec.offset;
      return {};
    }
    case Op::kStatistics: {
      if (statistics) return Err(rec.offset, "a second Statistics record in the summary");
      Statistics s;
      if (const char* field = internal::DecodeStatistics(rec.content, &s)) return bad_field(field);
      statistics = std::move(s);
      return {};
    }
    case Op::kChunkIndex: {
      internal::ChunkIndexRecord index;
      if (const char* field = internal::DecodeChunkIndex(rec.content, &index))
        return bad_field(field);
      const ChunkIndexEntry& e = index.entry;
      if (e.chunk_start_offset < data.begin || e.chunk_start_offset >= data.end ||
          e.chunk_length > data.end - e.chunk_start_offset ||
          bytes[e.chunk_start_offset] != static_cast<std::uint8_t>(Op::kChunk)) {
        return Err(rec.offset, "ChunkIndex: chunk_start_offset " +
                                   std::to_string(e.chunk_start_offset) + " (length " +
                                   std::to_string(e.chunk_length) +
                                   ") does not point at a Chunk record in the data section");
      }
      chunks.push_back(e);
      return {};
    }
    case Op::kMetadataIndex: {
      internal::MetadataIndexRecord index;
      if (const char* field = internal::DecodeMetadataIndex(rec.content, &index))
        return bad_field(field);
      metadata_indexes.push_back(std::move(index));
      return {};
    }
    case Op::kSummaryOffset: {
      internal::SummaryOffsetRecord group;
      if (const char* field = internal::DecodeSummaryOffset(rec.content, &group))
        return bad_field(field);
      if (group.group_start < data.end || group.group_start > summary_end ||
          group.group_length > summary_end - group.group_start ||
          (group.group_length > 0 && bytes[group.group_start] != group.group_opcode)) {
        return Err(rec.offset, "SummaryOffset: the " + internal::OpName(group.group_opcode) +
                                   " group at " + std::to_string(group.group_start) + " (length " +
                                   std::to_string(group.group_length) +
                                   ") is not a group of those records in the summary");
      }
      return {};
    }
    case Op::kAttachmentIndex: {
      AttachmentInfo index;
      if (const char* field = internal::DecodeAttachmentIndex(rec.content, &index))
        return bad_field(field);
      if (index.offset < data.begin || index.offset >= data.end ||
          index.length > data.end - index.offset ||
          bytes[index.offset] != static_cast<std::uint8_t>(Op::kAttachment)) {
        return Err(rec.offset, "AttachmentIndex: offset " + std::to_string(index.offset) +
                                   " (length " + std::to_string(index.length) +
                                   ") does not point at an Attachment record in the data section");
      }
      attachment_indexes.push_back(std::move(index));
      return {};
    }
    case Op::kHeader:
    case Op::kFooter:
    case Op::kMessage:
    case Op::kChunk:
    case Op::kMessageIndex:
    case Op::kAttachment:
    case Op::kMetadata:
    case Op::kDataEnd:
      return Err(rec.offset,
                 internal::OpName(rec.opcode) + " record is not allowed in the summary");
  }
  return {};  // unknown opcode: skipped
}

Result<Metadata> Reader::State::ReadMetadata(const internal::MetadataIndexRecord& index) const {
  auto bad = [&](const std::string& what) {
    return Err(index.offset,
               "Metadata (named by a MetadataIndex as '" + index.name + "'): " + what);
  };
  if (index.offset < data.begin || index.offset >= data.end ||
      index.length > data.end - index.offset) {
    return bad("offset/length " + std::to_string(index.length) + " is outside the data section");
  }
  std::uint64_t pos = 0;
  RecordView rec;
  if (internal::ReadRecord(bytes.subspan(index.offset, index.length), index.offset, &pos, &rec) !=
          internal::NextRecord::kOk ||
      pos != index.length || rec.opcode != static_cast<std::uint8_t>(Op::kMetadata)) {
    return bad("no Metadata record of that length there");
  }
  Metadata metadata;
  if (const char* field = internal::DecodeMetadata(rec.content, &metadata)) {
    return bad(std::string("field ") + field + " runs past the record");
  }
  return metadata;
}

namespace {

/// Builds Info from a scan of the data section.
class InfoVisitor : public internal::DataVisitor {
 public:
  explicit InfoVisitor(Info* info) : info_(info) {}
  void OnSchema(const Schema& schema, std::uint64_t offset) override {
    info_->schemas.push_back(schema);
    ++info_->statistics.schema_count;
    schema_offsets[schema.id] = offset;
  }
  void OnChannel(const Channel& channel, std::uint64_t offset) override {
    info_->channels.push_back(channel);
    ++info_->statistics.channel_count;
    channel_offsets[channel.id] = offset;
  }
  std::map<std::uint16_t, std::uint64_t> schema_offsets, channel_offsets;
  bool OnMessage(const Channel& channel, const Schema*, const internal::MessageView& m) override {
    Statistics& s = info_->statistics;
    if (s.message_count++ == 0) {
      s.message_start_time_ns = s.message_end_time_ns = m.log_time_ns;
    } else {
      s.message_start_time_ns = std::min(s.message_start_time_ns, m.log_time_ns);
      s.message_end_time_ns = std::max(s.message_end_time_ns, m.log_time_ns);
    }
    ++s.channel_message_counts[channel.id];
    return true;
  }
  void OnChunk(const ChunkIndexEntry& chunk) override {
    info_->chunks.push_back(chunk);
    ++info_->statistics.chunk_count;
  }
  void OnMetadata(const Metadata& metadata) override {
    info_->metadata.push_back(metadata);
    ++info_->statistics.metadata_count;
  }
  void OnAttachment(const AttachmentInfo& attachment) override {
    info_->attachments.push_back(attachment);
    ++info_->statistics.attachment_count;
  }

 private:
  Info* info_;
};

class MessageVisitor : public internal::DataVisitor {
 public:
  using Visit = std::function<bool(const Channel&, const Schema*, const Message&)>;
  explicit MessageVisitor(const Visit& visit) : visit_(visit) {}
  bool OnMessage(const Channel& channel, const Schema* schema,
                 const internal::MessageView& m) override {
    message_.channel_id = m.channel_id;
    message_.sequence = m.sequence;
    message_.log_time_ns = m.log_time_ns;
    message_.publish_time_ns = m.publish_time_ns;
    message_.data.assign(m.data.begin(), m.data.end());
    return visit_(channel, schema, message_);
  }

 private:
  const Visit& visit_;
  Message message_;
};

}  // namespace

Result<Reader> Reader::Open(const std::filesystem::path& path, ReadOptions options) {
  auto state = std::make_unique<State>();
  state->name = path.string();
  state->options = options;
  if (auto ok = state->mapped.Map(path); !ok) return std::unexpected(ok.error());
  state->bytes = state->mapped.bytes();
  if (auto ok = state->Frame(); !ok) return std::unexpected(ok.error());
  return Reader(std::move(state));
}

Result<Reader> Reader::FromBytes(std::vector<std::uint8_t> bytes, std::string name,
                                 ReadOptions options) {
  auto state = std::make_unique<State>();
  state->name = std::move(name);
  state->options = options;
  state->owned = std::move(bytes);
  state->bytes = state->owned;
  if (auto ok = state->Frame(); !ok) return std::unexpected(ok.error());
  return Reader(std::move(state));
}

Reader::Reader(std::unique_ptr<State> state) : state_(std::move(state)) {}
Reader::Reader(Reader&&) noexcept = default;
Reader& Reader::operator=(Reader&&) noexcept = default;
Reader::~Reader() = default;

bool Reader::has_summary() const {
  TRIPRTD_THROW_UNLESS(state_ != nullptr, "mcap::Reader used after being moved from");
  return state_->has_summary;
}

Result<Info> Reader::ReadInfo() const {
  TRIPRTD_THROW_UNLESS(state_ != nullptr, "mcap::Reader used after being moved from");
  const State& s = *state_;
  Info info;
  info.profile = s.header.profile;
  info.library = s.header.library;
  info.has_summary = s.has_summary;
  info.truncated_bytes = s.truncated_bytes;
  if (s.has_summary && s.statistics && !s.SummaryIncomplete(*s.statistics)) {
    info.statistics = *s.statistics;
    info.schemas = s.schemas;
    info.channels = s.channels;
    info.chunks = s.chunks;
    info.attachments = s.attachment_indexes;
    for (const auto& index : s.metadata_indexes) {
      auto metadata = s.ReadMetadata(index);
      if (!metadata) return std::unexpected(metadata.error());
      info.metadata.push_back(std::move(*metadata));
    }
    return info;
  }
  // No summary, one without Statistics, or one that leaves out records its Statistics count
  // (the spec lets it): one pass over the data section, merged with what the summary has.
  Info scanned = info;
  InfoVisitor visitor(&scanned);
  if (auto ok = internal::ScanDataSection(s.data, &visitor); !ok)
    return std::unexpected(ok.error());
  if (!s.has_summary) {
    // By id, as from a summary (the scan sees them in first use).
    std::sort(scanned.schemas.begin(), scanned.schemas.end(),
              [](auto& a, auto& b) { return a.id < b.id; });
    std::sort(scanned.channels.begin(), scanned.channels.end(),
              [](auto& a, auto& b) { return a.id < b.id; });
    return scanned;
  }
  if (auto ok = s.MergeScanned(scanned, visitor.schema_offsets, visitor.channel_offsets, &info);
      !ok) {
    return std::unexpected(ok.error());
  }
  return info;
}

bool Reader::State::SummaryIncomplete(const Statistics& st) const {
  const auto has_channel = [&](std::uint16_t id) {
    return std::any_of(channels.begin(), channels.end(),
                       [&](const Channel& c) { return c.id == id; });
  };
  const auto has_schema = [&](std::uint16_t id) {
    return std::any_of(schemas.begin(), schemas.end(), [&](const Schema& x) { return x.id == id; });
  };
  if (schemas.size() < st.schema_count || channels.size() < st.channel_count ||
      metadata_indexes.size() < st.metadata_count || chunks.size() < st.chunk_count ||
      attachment_indexes.size() < st.attachment_count) {
    return true;
  }
  for (const auto& [id, count] : st.channel_message_counts) {
    if (count > 0 && !has_channel(id)) return true;
  }
  return std::any_of(channels.begin(), channels.end(), [&](const Channel& c) {
    return c.schema_id != 0 && !has_schema(c.schema_id);
  });
}

// The summary's records, and the scan's where the summary has none; a schema or channel in both
// must be the same record. Statistics: the summary's when it has them.
Result<void> Reader::State::MergeScanned(
    const Info& scanned, const std::map<std::uint16_t, std::uint64_t>& scanned_schema_offsets,
    const std::map<std::uint16_t, std::uint64_t>& scanned_channel_offsets, Info* info) const {
  info->statistics = statistics ? *statistics : scanned.statistics;
  info->schemas = schemas;
  for (const Schema& x : scanned.schemas) {
    Result<bool> kept =
        KeepOnce(&info->schemas, schema_offsets, x, scanned_schema_offsets.at(x.id), "schema");
    if (!kept) return std::unexpected(kept.error());
  }
  info->channels = channels;
  for (const Channel& x : scanned.channels) {
    Result<bool> kept =
        KeepOnce(&info->channels, channel_offsets, x, scanned_channel_offsets.at(x.id), "channel");
    if (!kept) return std::unexpected(kept.error());
  }
  std::sort(info->schemas.begin(), info->schemas.end(),
            [](auto& a, auto& b) { return a.id < b.id; });
  std::sort(info->channels.begin(), info->channels.end(),
            [](auto& a, auto& b) { return a.id < b.id; });
  info->chunks = chunks.size() >= scanned.chunks.size() ? chunks : scanned.chunks;
  // A Metadata Index is never required: the data section's Metadata records are the whole list.
  info->metadata = scanned.metadata;
  info->attachments = scanned.attachments;  // an Attachment Index is never required either
  return {};
}

Result<Attachment> Reader::ReadAttachment(const AttachmentInfo& where) const {
  TRIPRTD_THROW_UNLESS(state_ != nullptr, "mcap::Reader used after being moved from");
  const State& s = *state_;
  const auto bad = [&](const std::string& what) {
    return s.Err(where.offset, "Attachment '" + where.name + "': " + what);
  };
  if (where.offset < s.data.begin || where.offset >= s.data.end ||
      where.length > s.data.end - where.offset) {
    return bad("offset/length " + std::to_string(where.length) + " is outside the data section");
  }
  std::uint64_t pos = 0;
  RecordView rec;
  if (internal::ReadRecord(s.bytes.subspan(where.offset, where.length), where.offset, &pos, &rec) !=
          internal::NextRecord::kOk ||
      pos != where.length || rec.opcode != static_cast<std::uint8_t>(Op::kAttachment)) {
    return bad("no Attachment record of that length there");
  }
  internal::AttachmentView view;
  if (Result<AttachmentInfo> ok = internal::DecodeAttachmentAt(rec, &view); !ok) {
    return s.Err(where.offset, ok.error().message);
  }
  return Attachment{view.log_time_ns, view.create_time_ns, view.name, view.media_type,
                    std::vector<std::uint8_t>(view.data.begin(), view.data.end())};
}

Result<void> Reader::ForEachMessage(
    const std::function<bool(const Channel&, const Schema*, const Message&)>& visit) const {
  TRIPRTD_THROW_UNLESS(state_ != nullptr, "mcap::Reader used after being moved from");
  MessageVisitor visitor(visit);
  return internal::ScanDataSection(state_->data, &visitor);
}

}  // namespace triprtd::mcap
