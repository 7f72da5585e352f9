#pragma once
/// YAML configuration reading with errors that name the file, line and key path.
///
/// Loaders are written in a direct style against ConfigNode, which throws ConfigError for a
/// missing key, a wrong type or a value out of range; `ParseConfig` converts that into a
/// `Result` at the loader's public boundary, so callers see errors as values. yaml-cpp stays
/// inside this library: nothing that includes this header sees it.

#include <cstddef>
#include <filesystem>
#include <initializer_list>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "triprtd/common/result.h"

namespace triprtd::config {

/// A configuration error; its message already names the source and key.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A YAML node together with where it came from (source file and dotted key path).
class ConfigNode {
 public:
  /// Parses a file. Fails with a message naming the file if it is missing or not YAML.
  static Result<ConfigNode> LoadFile(const std::filesystem::path& path);
  /// Parses text; `source_name` stands in for the file name in messages.
  static Result<ConfigNode> LoadString(std::string_view text, std::string source_name);

  const std::string& source() const { return source_; }
  const std::string& path() const { return path_; }
  bool IsMap() const;
  bool IsSequence() const;
  /// The number of entries of a sequence (0 for anything else).
  std::size_t Size() const;
  /// Entry `i` of a sequence; its errors read "source:line: path[i].key: …".
  ConfigNode Entry(std::size_t i) const;
  /// The node re-emitted as YAML (comments and layout dropped): stable text to hash.
  std::string Dump() const;

  bool Has(std::string_view key) const;
  /// Required child mapping or sequence.
  ConfigNode Child(std::string_view key) const;
  std::optional<ConfigNode> OptionalChild(std::string_view key) const;
  /// Names of the keys of a mapping, in file order.
  std::vector<std::string> Keys() const;

  double GetDouble(std::string_view key) const;
  double GetDoubleOr(std::string_view key, double fallback) const;
  /// Required number in [lo, hi] (inclusive); NaN and inf are rejected.
  double GetDoubleIn(std::string_view key, double lo, double hi) const;
  /// Required number > 0.
  double GetPositive(std::string_view key) const;
  int GetInt(std::string_view key) const;
  int GetIntOr(std::string_view key, int fallback) const;
  bool GetBoolOr(std::string_view key, bool fallback) const;
  std::string GetString(std::string_view key) const;
  std::string GetStringOr(std::string_view key, std::string fallback) const;
  /// Required sequence of numbers; `expected_size` < 0 accepts any length.
  std::vector<double> GetDoubles(std::string_view key, int expected_size = -1) const;
  /// Optional sequence of scalars as strings (absent or null: empty). `hint` is added to the
  /// error for an entry that is not a scalar.
  std::vector<std::string> GetStringsOr(std::string_view key, std::string_view hint = {}) const;

  /// Fails if the mapping has a key outside `allowed` (catches typos such as "mas:").
  void RejectUnknownKeys(std::initializer_list<std::string_view> allowed) const;

  /// Throws ConfigError "source:line: path.key: message".
  [[noreturn]] void Throw(std::string_view key, std::string_view message) const;

 private:
  struct Node;  // a YAML::Node (reference semantics: shared, never written)
  ConfigNode(std::shared_ptr<const Node> node, std::string source, std::string path)
      : node_(std::move(node)), source_(std::move(source)), path_(std::move(path)) {}
  std::string KeyPath(std::string_view key) const;
  ConfigNode Required(std::string_view key) const;
  std::string Location(const Node& at) const;

  std::shared_ptr<const Node> node_;
  std::string source_;
  std::string path_;
};

/// The YAML file `base` with each "key.path=value" of `sets` applied: the key must exist already
/// (a typo cannot add a setting nobody reads), the value is parsed as YAML (a number, a list, a
/// flow map). Errors name the file and the key. For test fixtures derived from a project config
/// (tests/system/small_bundle.sh) instead of text edits; comments are not kept.
Result<std::string> DeriveConfigText(const std::filesystem::path& base,
                                     const std::vector<std::string>& sets);

/// A path from a config file: as given if it exists (paths are written from the repository
/// root), else relative to the config file's folder.
std::filesystem::path ResolveConfigPath(const std::filesystem::path& path,
                                        const std::filesystem::path& config_file);

/// Runs `parse()` (which may throw ConfigError) and returns its value or the error.
template <typename Fn>
auto ParseConfig(Fn&& parse) -> Result<decltype(parse())> {
  try {
    return parse();
  } catch (const ConfigError& error) {
    return Fail(error.what());
  }
}

}  // namespace triprtd::config
