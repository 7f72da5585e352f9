#pragma once
/// The offline artifact bundle: a directory of files plus manifest.json holding the format
/// version, a hash of the configuration that produced it, and a SHA-256 per file. Readers
/// verify a file against the manifest before trusting it (DESIGN.md §3).

#include <filesystem>
#include <map>
#include <string>

#include "triprtd/common/result.h"

namespace triprtd::bundle {

inline constexpr int kManifestFormatVersion = 1;
inline constexpr const char* kManifestName = "manifest.json";

struct FileEntry {
  std::string sha256;  ///< lowercase hex
  std::uintmax_t bytes = 0;
  int format_version = 0;  ///< of the file's own format
};

struct Manifest {
  int format_version = kManifestFormatVersion;
  std::string config_hash;  ///< SHA-256 of the configuration text that produced the bundle
  std::map<std::string, FileEntry> files;
};

/// SHA-256 of bytes / of a file's content, lowercase hex.
std::string Sha256Hex(const std::string& bytes);
Result<std::string> Sha256OfFile(const std::filesystem::path& file);

/// Reads `dir`/manifest.json; a missing or malformed manifest is an error naming the file.
Result<Manifest> ReadManifest(const std::filesystem::path& dir);
/// Writes `dir`/manifest.json atomically (temporary name, then rename).
Result<void> WriteManifest(const std::filesystem::path& dir, const Manifest& manifest);
/// Records `name` (a file in `dir`) in the manifest with its checksum and size.
Result<void> AddFile(const std::filesystem::path& dir, const std::string& name,
                     int file_format_version, Manifest* manifest);
/// Checks that `name` is listed, has the expected format version, and matches its checksum;
/// the error names the file and what differs.
Result<void> VerifyFile(const std::filesystem::path& dir, const Manifest& manifest,
                        const std::string& name, int expected_format_version);

}  // namespace triprtd::bundle
