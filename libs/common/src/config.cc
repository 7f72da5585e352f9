#include "triprtd/common/config.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace triprtd {
namespace {

std::string Describe(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

}  // namespace

Result<ConfigNode> ConfigNode::LoadFile(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return Fail(path.string() + ": config file not found");
  }
  try {
    return ConfigNode(YAML::LoadFile(path.string()), path.string(), "");
  } catch (const YAML::Exception& error) {
    return Fail(path.string() + ":" + std::to_string(error.mark.line + 1) +
                ": not valid YAML: " + error.msg);
  }
}

Result<ConfigNode> ConfigNode::LoadString(std::string_view text, std::string source_name) {
  try {
    YAML::Node node = YAML::Load(std::string(text));
    return ConfigNode(std::move(node), source_name, "");
  } catch (const YAML::Exception& error) {
    return Fail(source_name + ":" + std::to_string(error.mark.line + 1) +
                ": not valid YAML: " + error.msg);
  }
}

std::string ConfigNode::KeyPath(std::string_view key) const {
  if (path_.empty()) return std::string(key);
  if (key.empty()) return path_;
  return path_ + "." + std::string(key);
}

std::string ConfigNode::Location(const YAML::Node& at) const {
  const YAML::Mark mark = at.Mark();
  if (mark.is_null()) return source_;
  return source_ + ":" + std::to_string(mark.line + 1);
}

void ConfigNode::Throw(std::string_view key, std::string_view message) const {
  // YAML::Node has reference semantics: operator= would overwrite node_'s content, so
  // rebind with reset() instead.
  YAML::Node at;
  at.reset(node_);
  if (!key.empty() && node_.IsMap() && node_[std::string(key)]) at.reset(node_[std::string(key)]);
  throw ConfigError(Location(at) + ": " + KeyPath(key) + ": " + std::string(message));
}

bool ConfigNode::Has(std::string_view key) const {
  return node_.IsMap() && static_cast<bool>(node_[std::string(key)]);
}

YAML::Node ConfigNode::Required(std::string_view key) const {
  if (!node_.IsMap()) Throw("", "expected a mapping");
  YAML::Node child = node_[std::string(key)];
  if (!child || child.IsNull()) Throw(key, "missing (required)");
  return child;
}

ConfigNode ConfigNode::Child(std::string_view key) const {
  return ConfigNode(Required(key), source_, KeyPath(key));
}

std::optional<ConfigNode> ConfigNode::OptionalChild(std::string_view key) const {
  if (!Has(key)) return std::nullopt;
  return Child(key);
}

std::vector<std::string> ConfigNode::Keys() const {
  std::vector<std::string> keys;
  if (!node_.IsMap()) return keys;
  for (const auto& entry : node_) {
    // `{[1, 2]: x}` is valid YAML but names no key; as<std::string>() would throw
    // YAML::TypedBadConversion, which ParseConfig does not turn into an error value (found by
    // tests/fuzz/config_fuzz.cc).
    if (entry.first.IsSequence() || entry.first.IsMap()) {
      throw ConfigError(Location(entry.first) + ": " + (path_.empty() ? "" : path_ + ": ") +
                        "a key must be a name, not a sequence or mapping");
    }
    keys.push_back(entry.first.as<std::string>());
  }
  return keys;
}

double ConfigNode::GetDouble(std::string_view key) const {
  const YAML::Node child = Required(key);
  double value = 0.0;
  try {
    if (!child.IsScalar()) Throw(key, "expected a number");
    value = child.as<double>();
  } catch (const YAML::BadConversion&) {
    Throw(key, "expected a number, got '" + child.Scalar() + "'");
  }
  if (!std::isfinite(value)) Throw(key, "must be finite, got " + Describe(value));
  return value;
}

double ConfigNode::GetDoubleOr(std::string_view key, double fallback) const {
  return Has(key) ? GetDouble(key) : fallback;
}

double ConfigNode::GetDoubleIn(std::string_view key, double lo, double hi) const {
  const double value = GetDouble(key);
  if (value < lo || value > hi) {
    Throw(key, "must be in [" + Describe(lo) + ", " + Describe(hi) + "], got " + Describe(value));
  }
  return value;
}

double ConfigNode::GetPositive(std::string_view key) const {
  const double value = GetDouble(key);
  if (!(value > 0.0)) Throw(key, "must be > 0, got " + Describe(value));
  return value;
}

int ConfigNode::GetInt(std::string_view key) const {
  const YAML::Node child = Required(key);
  try {
    if (!child.IsScalar()) Throw(key, "expected an integer");
    return child.as<int>();
  } catch (const YAML::BadConversion&) {
    Throw(key, "expected an integer, got '" + child.Scalar() + "'");
  }
}

int ConfigNode::GetIntOr(std::string_view key, int fallback) const {
  return Has(key) ? GetInt(key) : fallback;
}

bool ConfigNode::GetBoolOr(std::string_view key, bool fallback) const {
  if (!Has(key)) return fallback;
  const YAML::Node child = Required(key);
  try {
    if (!child.IsScalar()) Throw(key, "expected true or false");
    return child.as<bool>();
  } catch (const YAML::BadConversion&) {
    Throw(key, "expected true or false, got '" + child.Scalar() + "'");
  }
}

std::string ConfigNode::GetString(std::string_view key) const {
  const YAML::Node child = Required(key);
  if (!child.IsScalar()) Throw(key, "expected a string");
  return child.Scalar();
}

std::string ConfigNode::GetStringOr(std::string_view key, std::string fallback) const {
  return Has(key) ? GetString(key) : fallback;
}

std::vector<double> ConfigNode::GetDoubles(std::string_view key, int expected_size) const {
  const YAML::Node child = Required(key);
  if (!child.IsSequence()) Throw(key, "expected a list of numbers");
  if (expected_size >= 0 && static_cast<int>(child.size()) != expected_size) {
    Throw(key, "expected " + std::to_string(expected_size) + " numbers, got " +
                   std::to_string(child.size()));
  }
  std::vector<double> values;
  values.reserve(child.size());
  for (std::size_t i = 0; i < child.size(); ++i) {
    double value = 0.0;
    try {
      value = child[i].as<double>();
    } catch (const YAML::BadConversion&) {
      Throw(key, "entry " + std::to_string(i) + ": expected a number, got '" + child[i].Scalar() +
                     "'");
    }
    if (!std::isfinite(value)) {
      Throw(key, "entry " + std::to_string(i) + ": must be finite, got " + Describe(value));
    }
    values.push_back(value);
  }
  return values;
}

void ConfigNode::RejectUnknownKeys(std::initializer_list<std::string_view> allowed) const {
  for (const std::string& key : Keys()) {
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
      std::string list;
      for (std::string_view name : allowed) list += (list.empty() ? "" : ", ") + std::string(name);
      Throw(key, "unknown key (allowed here: " + list + ")");
    }
  }
}

}  // namespace triprtd
