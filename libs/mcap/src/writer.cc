// MCAP writer: the layout is the spec's "Multiple Messages with Chunk Indices" diagram, with
// Schema/Channel records written in the data section (outside chunks) as they are added, which
// the spec allows (a Channel must precede the first Message using it, anywhere earlier in the
// file).

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <system_error>

#include "compression_internal.h"
#include "encoding_internal.h"
#include "records_internal.h"
#include "triprtd/common/check.h"
#include "triprtd/mcap/mcap.h"

namespace triprtd::mcap {

using internal::Bytes;
using internal::ByteWriter;
using internal::MessageIndexEntries;

namespace {

// Array<Tuple<Timestamp, uint64>> has a uint32 byte length: at most this many entries.
constexpr std::size_t kMaxIndexEntries = std::numeric_limits<std::uint32_t>::max() / 16;

}  // namespace

struct Writer::State {
  std::filesystem::path path;
  std::filesystem::path part_path;
  WriterOptions options;
  std::unique_ptr<char[]> file_buffer;  // outlives `file` (closed in ~State or Finish)
  std::FILE* file = nullptr;
  std::uint64_t offset = 0;    // bytes handed to `file`
  std::uint32_t crc = 0;       // data-section CRC, then the summary CRC
  std::optional<Error> error;  // the first I/O failure; nothing is written after it
  bool closed = false;

  std::vector<Schema> schemas;    // id = index + 1
  std::vector<Channel> channels;  // id = index
  Statistics statistics;

  // The open chunk: uncompressed records and, per channel id, (log_time, offset) entries.
  std::vector<std::uint8_t> chunk;
  std::vector<MessageIndexEntries> chunk_entries;
  std::uint64_t chunk_messages = 0;
  std::uint64_t chunk_start_ns = 0;
  std::uint64_t chunk_end_ns = 0;
  bool chunk_in_order = true;  // every message so far at or after the one before it

  std::vector<internal::ChunkIndexRecord> chunk_indexes;
  std::vector<internal::MetadataIndexRecord> metadata_indexes;
  std::vector<AttachmentInfo> attachment_indexes;

  std::optional<internal::ZstdCompressor> zstd;
  std::vector<std::uint8_t> compressed;
  std::vector<std::uint8_t> scratch;

  ~State();
  Result<void> Usable() const;
  Result<void> IoError(const std::string& what);
  Result<void> Emit(Bytes bytes);
  Result<void> FlushChunk();
  void SortChunk();
  Result<void> Finish();
};

Writer::State::~State() {
  if (file == nullptr) return;
  // Not closed: keep what was written (the open chunk included) so that the `.part` file reads
  // as a truncated recording; never throw from here.
  try {
    if (!error) (void)FlushChunk();
  } catch (...) {
  }
  std::fclose(file);
}

Result<void> Writer::State::Usable() const {
  if (error) return std::unexpected(*error);
  if (closed) return Fail(path.string() + ": writer is already closed");
  return {};
}

Result<void> Writer::State::IoError(const std::string& what) {
  error = Error{part_path.string() + ": " + what + " failed: " + std::strerror(errno)};
  return std::unexpected(*error);
}

Result<void> Writer::State::Emit(Bytes bytes) {
  if (error) return std::unexpected(*error);
  if (std::fwrite(bytes.data(), 1, bytes.size(), file) != bytes.size()) return IoError("write");
  crc = internal::Crc32(bytes, crc);
  offset += bytes.size();
  return {};
}

// Rewrites the open chunk with its messages in log-time order (stable: equal times keep the
// order they came in), so that a reader streaming a chunk need not sort (issue 24); the
// message index entries follow the records to their new offsets.
void Writer::State::SortChunk() {
  struct Entry {
    std::uint64_t log_time, offset, size;
    std::uint16_t channel;
  };
  std::vector<Entry> entries;
  entries.reserve(chunk_messages);
  for (std::size_t id = 0; id < chunk_entries.size(); ++id) {
    for (const auto& [log_time, at] : chunk_entries[id])
      entries.push_back({log_time, at, 0, static_cast<std::uint16_t>(id)});
    chunk_entries[id].clear();
  }
  std::sort(entries.begin(), entries.end(),
            [](const Entry& a, const Entry& b) { return a.offset < b.offset; });
  for (std::size_t i = 0; i < entries.size(); ++i)
    entries[i].size =
        (i + 1 < entries.size() ? entries[i + 1].offset : chunk.size()) - entries[i].offset;
  std::stable_sort(entries.begin(), entries.end(),
                   [](const Entry& a, const Entry& b) { return a.log_time < b.log_time; });
  scratch.clear();
  scratch.reserve(chunk.size());
  for (const Entry& e : entries) {
    chunk_entries[e.channel].emplace_back(e.log_time, scratch.size());
    const auto from = chunk.begin() + static_cast<std::ptrdiff_t>(e.offset);
    scratch.insert(scratch.end(), from, from + static_cast<std::ptrdiff_t>(e.size));
  }
  chunk.swap(scratch);
  chunk_in_order = true;
}

Result<void> Writer::State::FlushChunk() {
  if (chunk_messages == 0) return {};
  if (!chunk_in_order) SortChunk();
  internal::ChunkRecord record;
  record.message_start_time_ns = chunk_start_ns;
  record.message_end_time_ns = chunk_end_ns;
  record.uncompressed_size = chunk.size();
  record.uncompressed_crc = internal::Crc32(chunk);
  Bytes records(chunk);
  if (options.compress) {
    Result<void> ok =
        zstd ? zstd->Compress(chunk, &compressed) : internal::CompressLz4(chunk, &compressed);
    if (!ok) {
      error = Error{part_path.string() + ": " + ok.error().message};
      return std::unexpected(*error);
    }
    record.compression = options.compression;
    records = compressed;
  }

  internal::ChunkIndexRecord index;
  index.entry.message_start_time_ns = chunk_start_ns;
  index.entry.message_end_time_ns = chunk_end_ns;
  index.entry.chunk_start_offset = offset;
  index.entry.compression = record.compression;
  index.entry.compressed_size = records.size();
  index.entry.uncompressed_size = chunk.size();

  scratch.clear();
  ByteWriter out(&scratch);
  index.entry.chunk_length =
      internal::EncodeChunkPrefix(record, records.size(), &out) + records.size();
  if (auto ok = Emit(scratch); !ok) return ok;
  if (auto ok = Emit(records); !ok) return ok;

  // One MessageIndex per channel with messages in the chunk, right after it (spec "Message
  // Index"), in channel id order.
  scratch.clear();
  for (std::size_t id = 0; id < chunk_entries.size(); ++id) {
    if (chunk_entries[id].empty()) continue;
    index.message_index_offsets.emplace(static_cast<std::uint16_t>(id), offset + scratch.size());
    internal::EncodeMessageIndex(static_cast<std::uint16_t>(id), chunk_entries[id], &out);
    chunk_entries[id].clear();
  }
  index.entry.message_index_length = scratch.size();
  if (auto ok = Emit(scratch); !ok) return ok;

  chunk_indexes.push_back(std::move(index));
  ++statistics.chunk_count;
  chunk.clear();
  chunk_messages = 0;
  chunk_in_order = true;
  return {};
}

Result<void> Writer::State::Finish() {
  if (auto ok = FlushChunk(); !ok) return ok;
  scratch.clear();
  ByteWriter out(&scratch);
  internal::EncodeDataEnd(crc, &out);  // CRC of every byte before DataEnd, magic included
  if (auto ok = Emit(scratch); !ok) return ok;

  internal::FooterRecord footer;
  crc = 0;  // from here: the summary CRC
  if (options.write_summary) {
    // Summary groups, each one opcode (spec "Summary Section"); Channels precede Statistics.
    footer.summary_start = offset;
    std::vector<internal::SummaryOffsetRecord> groups;
    scratch.clear();
    auto group = [&](internal::Op op, auto&& write_records) {
      const std::uint64_t start = footer.summary_start + scratch.size();
      write_records();
      const std::uint64_t length = footer.summary_start + scratch.size() - start;
      if (length > 0) groups.push_back({static_cast<std::uint8_t>(op), start, length});
    };
    group(internal::Op::kSchema, [&] {
      for (const Schema& s : schemas) internal::EncodeSchema(s, &out);
    });
    group(internal::Op::kChannel, [&] {
      for (const Channel& c : channels) internal::EncodeChannel(c, &out);
    });
    group(internal::Op::kStatistics, [&] { internal::EncodeStatistics(statistics, &out); });
    group(internal::Op::kChunkIndex, [&] {
      for (const auto& c : chunk_indexes) internal::EncodeChunkIndex(c, &out);
    });
    group(internal::Op::kMetadataIndex, [&] {
      for (const auto& m : metadata_indexes) internal::EncodeMetadataIndex(m, &out);
    });
    group(internal::Op::kAttachmentIndex, [&] {
      for (const auto& a : attachment_indexes) internal::EncodeAttachmentIndex(a, &out);
    });
    footer.summary_offset_start = footer.summary_start + scratch.size();
    for (const auto& g : groups) internal::EncodeSummaryOffset(g, &out);
    if (auto ok = Emit(scratch); !ok) return ok;
  }

  scratch.clear();
  internal::EncodeFooter(footer, &out);
  if (options.write_summary) {
    // summary_crc covers the summary and summary offset sections and the Footer up to and
    // including summary_offset_start (spec "Footer"): all but the last 4 bytes just encoded.
    footer.summary_crc = internal::Crc32(Bytes(scratch).first(scratch.size() - 4), crc);
    scratch.clear();
    internal::EncodeFooter(footer, &out);
  }
  out.Raw(Bytes(internal::kMagic));
  if (auto ok = Emit(scratch); !ok) return ok;

  if (std::fflush(file) != 0) return IoError("flush");
  if (::fsync(::fileno(file)) != 0) return IoError("fsync");
  std::FILE* f = file;
  file = nullptr;
  if (std::fclose(f) != 0) return IoError("close");
  std::error_code ec;
  std::filesystem::rename(part_path, path, ec);
  if (ec) {
    error = Error{part_path.string() + ": rename to " + path.string() + " failed: " + ec.message()};
    return std::unexpected(*error);
  }
  return {};
}

Result<Writer> Writer::Open(const std::filesystem::path& path, WriterOptions options) {
  if (options.chunk_size > internal::kMaxUncompressedChunkSize) {
    std::ostringstream msg;
    msg << path.string() << ": WriterOptions.chunk_size " << options.chunk_size
        << " exceeds the readable maximum of " << internal::kMaxUncompressedChunkSize << " bytes";
    return Fail(msg.str());
  }
  if (options.compress && options.compression != "zstd" && options.compression != "lz4") {
    return Fail(path.string() + ": WriterOptions.compression '" + options.compression +
                "' is not one of zstd, lz4");
  }
  if (options.compress && options.compression == "zstd" &&
      !internal::ValidZstdLevel(options.zstd_level)) {
    return Fail(path.string() + ": WriterOptions.zstd_level " + std::to_string(options.zstd_level) +
                " is not a zstd compression level");
  }
  auto state = std::make_unique<State>();
  state->path = path;
  state->part_path = path;
  state->part_path += ".part";
  state->options = std::move(options);
  state->file = std::fopen(state->part_path.c_str(), "wb");
  if (state->file == nullptr) {
    return Fail(state->part_path.string() + ": cannot create: " + std::strerror(errno));
  }
  // Small records (Schema, Channel, Metadata, MessageIndex, chunk prefixes) are buffered so
  // that they do not cost a syscall each; whole chunks go straight through.
  constexpr std::size_t kFileBuffer = std::size_t{256} * 1024;
  state->file_buffer = std::make_unique<char[]>(kFileBuffer);
  std::setvbuf(state->file, state->file_buffer.get(), _IOFBF, kFileBuffer);
  if (state->options.compress && state->options.compression == "zstd")
    state->zstd.emplace(state->options.zstd_level);

  ByteWriter out(&state->scratch);
  out.Raw(Bytes(internal::kMagic));
  internal::EncodeHeader({state->options.profile, state->options.library}, &out);
  if (auto ok = state->Emit(state->scratch); !ok) return std::unexpected(ok.error());
  return Writer(std::move(state));
}

Writer::Writer(std::unique_ptr<State> state) : state_(std::move(state)) {}
Writer::Writer(Writer&&) noexcept = default;
Writer& Writer::operator=(Writer&&) noexcept = default;
Writer::~Writer() = default;

Result<std::uint16_t> Writer::AddSchema(const std::string& name, const std::string& encoding,
                                        const std::string& data) {
  TRIPRTD_THROW_UNLESS(state_ != nullptr, "mcap::Writer used after being moved from");
  State& s = *state_;
  if (auto ok = s.Usable(); !ok) return std::unexpected(ok.error());
  for (const Schema& existing : s.schemas) {
    if (existing.name == name && existing.encoding == encoding && existing.data == data) {
      return existing.id;
    }
  }
  if (s.schemas.size() >= std::numeric_limits<std::uint16_t>::max()) {
    return Fail(s.path.string() + ": AddSchema: all 65535 schema ids are in use");
  }
  Schema schema{static_cast<std::uint16_t>(s.schemas.size() + 1), name, encoding, data};
  s.scratch.clear();
  ByteWriter out(&s.scratch);
  internal::EncodeSchema(schema, &out);
  if (auto ok = s.Emit(s.scratch); !ok) return std::unexpected(ok.error());
  s.schemas.push_back(std::move(schema));
  ++s.statistics.schema_count;
  return s.schemas.back().id;
}

Result<std::uint16_t> Writer::AddChannel(std::uint16_t schema_id, const std::string& topic,
                                         const std::string& message_encoding,
                                         const std::map<std::string, std::string>& metadata) {
  TRIPRTD_THROW_UNLESS(state_ != nullptr, "mcap::Writer used after being moved from");
  State& s = *state_;
  if (auto ok = s.Usable(); !ok) return std::unexpected(ok.error());
  if (schema_id > s.schemas.size()) {
    return Fail(s.path.string() + ": AddChannel(" + topic + "): schema_id " +
                std::to_string(schema_id) + " was not returned by AddSchema");
  }
  if (s.channels.size() > std::numeric_limits<std::uint16_t>::max()) {
    return Fail(s.path.string() + ": AddChannel(" + topic + "): all 65536 channel ids are in use");
  }
  Channel channel{static_cast<std::uint16_t>(s.channels.size()), schema_id, topic, message_encoding,
                  metadata};
  s.scratch.clear();
  ByteWriter out(&s.scratch);
  internal::EncodeChannel(channel, &out);
  if (auto ok = s.Emit(s.scratch); !ok) return std::unexpected(ok.error());
  s.channels.push_back(std::move(channel));
  s.chunk_entries.emplace_back();
  ++s.statistics.channel_count;
  return s.channels.back().id;
}

Result<void> Writer::Write(const Message& message) {
  TRIPRTD_THROW_UNLESS(state_ != nullptr, "mcap::Writer used after being moved from");
  State& s = *state_;
  TRIPRTD_THROW_UNLESS(message.channel_id < s.channels.size(),
                       "mcap::Writer::Write: channel_id " << message.channel_id
                                                          << " was not returned by AddChannel ("
                                                          << s.channels.size() << " channels)");
  if (auto ok = s.Usable(); !ok) return ok;
  const std::uint64_t record_size =
      internal::kRecordPrefixSize + internal::kMessagePrefixSize + message.data.size();
  if (record_size > internal::kMaxUncompressedChunkSize) {
    return Fail(s.path.string() + ": message of " + std::to_string(message.data.size()) +
                " bytes on " + s.channels[message.channel_id].topic +
                " exceeds the largest chunk a reader accepts");
  }
  if (s.chunk.size() + record_size > internal::kMaxUncompressedChunkSize ||
      s.chunk_entries[message.channel_id].size() == kMaxIndexEntries) {
    if (auto ok = s.FlushChunk(); !ok) return ok;
  }

  s.chunk_entries[message.channel_id].emplace_back(message.log_time_ns, s.chunk.size());
  ByteWriter out(&s.chunk);
  internal::EncodeMessage(message, &out);
  const std::uint64_t t = message.log_time_ns;
  if (s.chunk_messages++ == 0) {
    s.chunk_start_ns = s.chunk_end_ns = t;
  } else {
    s.chunk_in_order = s.chunk_in_order && t >= s.chunk_end_ns;
    s.chunk_start_ns = std::min(s.chunk_start_ns, t);
    s.chunk_end_ns = std::max(s.chunk_end_ns, t);
  }
  Statistics& stats = s.statistics;
  if (stats.message_count++ == 0) {
    stats.message_start_time_ns = stats.message_end_time_ns = t;
  } else {
    stats.message_start_time_ns = std::min(stats.message_start_time_ns, t);
    stats.message_end_time_ns = std::max(stats.message_end_time_ns, t);
  }
  ++stats.channel_message_counts[message.channel_id];

  if (s.chunk.size() >= s.options.chunk_size) return s.FlushChunk();
  return {};
}

Result<void> Writer::AddMetadata(const Metadata& metadata) {
  TRIPRTD_THROW_UNLESS(state_ != nullptr, "mcap::Writer used after being moved from");
  State& s = *state_;
  if (auto ok = s.Usable(); !ok) return ok;
  s.scratch.clear();
  ByteWriter out(&s.scratch);
  internal::MetadataIndexRecord index{s.offset, internal::EncodeMetadata(metadata, &out),
                                      metadata.name};
  if (auto ok = s.Emit(s.scratch); !ok) return ok;
  s.metadata_indexes.push_back(std::move(index));
  ++s.statistics.metadata_count;
  return {};
}

Result<void> Writer::AddAttachment(const Attachment& attachment) {
  TRIPRTD_THROW_UNLESS(state_ != nullptr, "mcap::Writer used after being moved from");
  State& s = *state_;
  if (auto ok = s.Usable(); !ok) return ok;
  s.scratch.clear();
  ByteWriter out(&s.scratch);
  AttachmentInfo index{s.offset,
                       internal::EncodeAttachment(attachment, &out),
                       attachment.log_time_ns,
                       attachment.create_time_ns,
                       attachment.data.size(),
                       attachment.name,
                       attachment.media_type};
  if (auto ok = s.Emit(s.scratch); !ok) return ok;
  s.attachment_indexes.push_back(std::move(index));
  ++s.statistics.attachment_count;
  return {};
}

Result<void> Writer::Close() {
  TRIPRTD_THROW_UNLESS(state_ != nullptr, "mcap::Writer used after being moved from");
  State& s = *state_;
  if (s.error) return std::unexpected(*s.error);
  if (s.closed) return {};
  auto ok = s.Finish();
  if (ok) s.closed = true;
  return ok;
}

std::uint64_t Writer::bytes_written() const {
  TRIPRTD_THROW_UNLESS(state_ != nullptr, "mcap::Writer used after being moved from");
  return state_->offset + state_->chunk.size();
}

const Statistics& Writer::statistics() const {
  TRIPRTD_THROW_UNLESS(state_ != nullptr, "mcap::Writer used after being moved from");
  return state_->statistics;
}

const std::filesystem::path& Writer::path() const {
  TRIPRTD_THROW_UNLESS(state_ != nullptr, "mcap::Writer used after being moved from");
  return state_->path;
}

}  // namespace triprtd::mcap
