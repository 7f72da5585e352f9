#pragma once
/// MCAP files (https://mcap.dev/spec, format version 0 — magic "\x89MCAP0\r\n"), written and read
/// from the published specification; no MCAP library is packaged for Debian (DESIGN.md §6).
///
/// Writer: Header, then Schema/Channel records as they are added, Message records in zstd
/// chunks (each chunk followed by its MessageIndex records), Metadata and Attachment records; on
/// Close the DataEnd record (with the data-section CRC), the summary section (Schemas, Channels,
/// Statistics, ChunkIndexes, MetadataIndexes, AttachmentIndexes), SummaryOffset records, the Footer
/// (with the summary CRC) and the closing magic. The file is written under `<path>.part` and
/// renamed to
/// `<path>` only by a successful Close, so a crashed recorder never leaves a file that looks
/// complete.
///
/// Reader: validates everything it reads (record lengths against the bytes present, CRCs where
/// non-zero, chunk sizes, zstd frames) and refuses a bad file with an Error naming the byte
/// offset and the record. It reads files with a summary (using it) and without one (a file
/// whose writer died, or one written with `write_summary = false`: it scans the data section).
/// Expected failures are Errors; nothing in a file can make it crash or allocate unbounded
/// memory (lengths are checked against the file size before allocation).

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "triprtd/common/result.h"

namespace triprtd::mcap {

struct Schema {
  std::uint16_t id = 0;  ///< > 0
  std::string name;      ///< fully qualified type, "triprtd::SensorState"
  std::string encoding;  ///< "omgidl"
  std::string data;      ///< the schema text
  bool operator==(const Schema&) const = default;
};

struct Channel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;  ///< "cdr"
  std::map<std::string, std::string> metadata;
  bool operator==(const Channel&) const = default;
};

struct Message {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time_ns = 0;      ///< when the recorder received it
  std::uint64_t publish_time_ns = 0;  ///< the DDS source timestamp
  std::vector<std::uint8_t> data;     ///< payload bytes verbatim (CDR with its 4-byte header)
  bool operator==(const Message&) const = default;
};

/// A file attached to the recording (a config, a bundle manifest): outside every chunk.
struct Attachment {
  std::uint64_t log_time_ns = 0;
  std::uint64_t create_time_ns = 0;
  std::string name;
  std::string media_type;  ///< e.g. "application/json"
  std::vector<std::uint8_t> data;
  bool operator==(const Attachment&) const = default;
};

/// An attachment without its bytes: where its record is and what it holds (Info; the summary's
/// Attachment Index says the same).
struct AttachmentInfo {
  std::uint64_t offset = 0;  ///< of the Attachment record's opcode
  std::uint64_t length = 0;  ///< the whole record
  std::uint64_t log_time_ns = 0;
  std::uint64_t create_time_ns = 0;
  std::uint64_t data_size = 0;
  std::string name;
  std::string media_type;
  bool operator==(const AttachmentInfo&) const = default;
};

struct Metadata {
  std::string name;
  std::map<std::string, std::string> entries;
  bool operator==(const Metadata&) const = default;
};

struct Statistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0;
  std::uint32_t attachment_count = 0;
  std::uint32_t metadata_count = 0;
  std::uint32_t chunk_count = 0;
  std::uint64_t message_start_time_ns = 0;
  std::uint64_t message_end_time_ns = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
  bool operator==(const Statistics&) const = default;
};

struct WriterOptions {
  std::string profile;                   ///< Header.profile ("" = none, as for DDS/CDR)
  std::string library = "triprtd-mcap";  ///< Header.library
  std::uint64_t chunk_size = 1u << 20;   ///< close a chunk at this many uncompressed bytes
  bool compress = true;                  ///< compressed chunks; false writes ""
  std::string compression = "zstd";      ///< with `compress`: "zstd" or "lz4" (one lz4 frame)
  int zstd_level = 3;
  bool write_summary = true;  ///< false only for tests of summary-less reading
};

class Writer {
 public:
  /// Creates `<path>.part` (parent directory must exist; an existing `<path>` is not touched
  /// until Close). Fails naming the path.
  static Result<Writer> Open(const std::filesystem::path& path, WriterOptions options = {});
  Writer(Writer&&) noexcept;
  Writer& operator=(Writer&&) noexcept;
  /// Without Close, the `.part` file is left as it is (readable without a summary): the open
  /// chunk is flushed but no DataEnd/Footer is written, so it reads as a truncated file
  /// (Reader with ReadOptions::allow_truncated), like one left by a crashed recorder.
  ~Writer();

  /// Returns the new schema id (1, 2, ...). Adding the same (name, encoding, data) again
  /// returns the existing id.
  Result<std::uint16_t> AddSchema(const std::string& name, const std::string& encoding,
                                  const std::string& data);
  /// Returns the new channel id (0, 1, ...). schema_id must have been returned by AddSchema
  /// (or be 0: a channel without a schema, as the spec allows).
  Result<std::uint16_t> AddChannel(std::uint16_t schema_id, const std::string& topic,
                                   const std::string& message_encoding,
                                   const std::map<std::string, std::string>& metadata = {});
  /// channel_id must have been returned by AddChannel (a contract violation otherwise: throws).
  Result<void> Write(const Message& message);
  Result<void> AddMetadata(const Metadata& metadata);
  /// Writes an Attachment record (with its CRC) and, on Close, its Attachment Index.
  Result<void> AddAttachment(const Attachment& attachment);
  /// Finishes the file and renames `<path>.part` to `<path>`. Idempotent.
  Result<void> Close();

  /// Bytes in the file so far, the open chunk's uncompressed size included (for splitting).
  std::uint64_t bytes_written() const;
  const Statistics& statistics() const;
  const std::filesystem::path& path() const;  ///< the final name

  struct State;

 private:
  explicit Writer(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

struct ChunkIndexEntry {
  std::uint64_t message_start_time_ns = 0;
  std::uint64_t message_end_time_ns = 0;
  std::uint64_t chunk_start_offset = 0;
  std::uint64_t chunk_length = 0;
  std::uint64_t message_index_length = 0;
  std::string compression;
  std::uint64_t compressed_size = 0;
  std::uint64_t uncompressed_size = 0;
  bool operator==(const ChunkIndexEntry&) const = default;
};

/// What `info` shows: from the summary when there is one, else from a scan.
struct Info {
  std::string profile;
  std::string library;
  bool has_summary = false;
  std::vector<Schema> schemas;    ///< by id
  std::vector<Channel> channels;  ///< by id
  Statistics statistics;
  std::vector<ChunkIndexEntry> chunks;
  std::vector<Metadata> metadata;
  std::vector<AttachmentInfo> attachments;
  /// Bytes at the end of a truncated file that were not read (only with
  /// ReadOptions::allow_truncated; 0 for a complete file).
  std::uint64_t truncated_bytes = 0;
  bool operator==(const Info&) const = default;
};

struct ReadOptions {
  /// By default a file without its Footer and trailing magic (a `.part` file, a recorder that
  /// died) is refused as truncated. With this set it is read up to its last complete record
  /// (a chunk cut in the middle is dropped with everything after it), and Info::truncated_bytes
  /// says how much was ignored.
  bool allow_truncated = false;
};

class Reader {
 public:
  /// Reads and validates the file's framing (magic, header, footer; the summary if present).
  /// The file is memory-mapped read-only; it must not shrink while the Reader exists.
  static Result<Reader> Open(const std::filesystem::path& path, ReadOptions options = {});
  /// The same for bytes in memory (fuzzing, tests). `name` appears in error messages.
  static Result<Reader> FromBytes(std::vector<std::uint8_t> bytes, std::string name = "<memory>",
                                  ReadOptions options = {});
  Reader(Reader&&) noexcept;
  Reader& operator=(Reader&&) noexcept;
  ~Reader();

  bool has_summary() const;
  /// Info from the summary, or (no summary) from scanning the whole data section.
  Result<Info> ReadInfo() const;
  /// The attachment `where` names (from Info::attachments), its CRC checked when non-zero.
  Result<Attachment> ReadAttachment(const AttachmentInfo& where) const;
  /// Every message in file order (the order the writer wrote them), with its channel (and the
  /// channel's schema, or nullptr for schema id 0). `visit` returns false to stop early. The
  /// whole data section is validated as it is read (data-section CRC if non-zero, chunk CRCs),
  /// so an Error can follow messages already visited (a chunk's are visited only once its CRC
  /// has matched; the data-section CRC is checked at DataEnd, after all of them).
  Result<void> ForEachMessage(
      const std::function<bool(const Channel&, const Schema*, const Message&)>& visit) const;

  struct State;

 private:
  explicit Reader(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

}  // namespace triprtd::mcap
