#include "triprtd/bundle/manifest.h"

#include <fstream>
#include <iomanip>
#include <sstream>

#include <openssl/evp.h>
#include <nlohmann/json.hpp>

#include "triprtd/common/file_io.h"

namespace triprtd::bundle {
namespace {

Result<std::string> ReadAll(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return Fail(file.string() + ": cannot open for reading");
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

}  // namespace

std::string Sha256Hex(const std::string& bytes) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  EVP_Digest(bytes.data(), bytes.size(), digest, &length, EVP_sha256(), nullptr);
  std::ostringstream hex;
  for (unsigned int i = 0; i < length; ++i) {
    hex << std::hex << std::setw(2) << std::setfill('0') << static_cast<int>(digest[i]);
  }
  return hex.str();
}

Result<std::string> Sha256OfFile(const std::filesystem::path& file) {
  Result<std::string> content = ReadAll(file);
  if (!content) return std::unexpected(content.error());
  return Sha256Hex(*content);
}

Result<Manifest> ReadManifest(const std::filesystem::path& dir) {
  const std::filesystem::path file = dir / kManifestName;
  Result<std::string> text = ReadAll(file);
  if (!text) return Fail(file.string() + ": bundle manifest missing (run the offline stages)");
  try {
    const nlohmann::json j = nlohmann::json::parse(*text);
    Manifest m;
    m.format_version = j.at("format_version").get<int>();
    if (m.format_version != kManifestFormatVersion) {
      return Fail(file.string() + ": format_version " + std::to_string(m.format_version) +
                  ", this build reads " + std::to_string(kManifestFormatVersion));
    }
    m.config_hash = j.at("config_hash").get<std::string>();
    for (const auto& [name, entry] : j.at("files").items()) {
      m.files[name] =
          FileEntry{entry.at("sha256").get<std::string>(), entry.at("bytes").get<std::uintmax_t>(),
                    entry.at("format_version").get<int>()};
    }
    return m;
  } catch (const nlohmann::json::exception& e) {
    return Fail(file.string() + ": malformed manifest: " + e.what());
  }
}

Result<void> WriteManifest(const std::filesystem::path& dir, const Manifest& manifest) {
  nlohmann::json j;
  j["format_version"] = manifest.format_version;
  j["config_hash"] = manifest.config_hash;
  j["files"] = nlohmann::json::object();
  for (const auto& [name, entry] : manifest.files) {
    j["files"][name] = {
        {"sha256", entry.sha256}, {"bytes", entry.bytes}, {"format_version", entry.format_version}};
  }
  return WriteFileAtomically(dir / kManifestName, j.dump(2) + "\n");
}

Result<void> AddFile(const std::filesystem::path& dir, const std::string& name,
                     int file_format_version, Manifest* manifest) {
  Result<std::string> hash = Sha256OfFile(dir / name);
  if (!hash) return std::unexpected(hash.error());
  std::error_code ec;
  const std::uintmax_t bytes = std::filesystem::file_size(dir / name, ec);
  if (ec) return Fail((dir / name).string() + ": " + ec.message());
  manifest->files[name] = FileEntry{*hash, bytes, file_format_version};
  return {};
}

Result<void> VerifyFile(const std::filesystem::path& dir, const Manifest& manifest,
                        const std::string& name, int expected_format_version) {
  const std::filesystem::path file = dir / name;
  const auto it = manifest.files.find(name);
  if (it == manifest.files.end()) {
    return Fail(file.string() + ": not listed in " + (dir / kManifestName).string());
  }
  if (it->second.format_version != expected_format_version) {
    return Fail(file.string() + ": format_version " + std::to_string(it->second.format_version) +
                " in the manifest, this build reads " + std::to_string(expected_format_version));
  }
  Result<std::string> hash = Sha256OfFile(file);
  if (!hash) return std::unexpected(hash.error());
  if (*hash != it->second.sha256) {
    return Fail(file.string() + ": checksum mismatch (manifest " + it->second.sha256.substr(0, 12) +
                "…, file " + hash->substr(0, 12) +
                "…): the file changed after the bundle was built");
  }
  return {};
}

}  // namespace triprtd::bundle
