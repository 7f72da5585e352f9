#include "triprtd/config/config_node.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include <yaml-cpp/yaml.h>

namespace triprtd::config {

struct ConfigNode::Node {
  YAML::Node yaml;
};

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
    return ConfigNode(std::make_shared<const Node>(Node{YAML::LoadFile(path.string())}),
                      path.string(), "");
  } catch (const YAML::Exception& error) {
    return Fail(path.string() + ":" + std::to_string(error.mark.line + 1) +
                ": not valid YAML: " + error.msg);
  }
}

Result<ConfigNode> ConfigNode::LoadString(std::string_view text, std::string source_name) {
  // Parsed before source_name is moved from: the error message needs it.
  YAML::Node yaml;
  try {
    yaml = YAML::Load(std::string(text));
  } catch (const YAML::Exception& error) {
    return Fail(source_name + ":" + std::to_string(error.mark.line + 1) +
                ": not valid YAML: " + error.msg);
  }
  return ConfigNode(std::make_shared<const Node>(Node{yaml}), std::move(source_name), "");
}

Result<std::string> DeriveConfigText(const std::filesystem::path& base,
                                     const std::vector<std::string>& sets) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(base, ec))
    return Fail(base.string() + ": config file not found");
  YAML::Node root;
  try {
    root = YAML::LoadFile(base.string());
  } catch (const YAML::Exception& error) {
    return Fail(base.string() + ":" + std::to_string(error.mark.line + 1) +
                ": not valid YAML: " + error.msg);
  }
  for (const std::string& set : sets) {
    const std::size_t eq = set.find('=');
    if (eq == std::string::npos || eq == 0)
      return Fail("--set '" + set + "': expected key.path=value");
    const std::string path = set.substr(0, eq);
    YAML::Node node = root;
    std::string walked;
    for (std::size_t at = 0; at <= path.size();) {
      const std::size_t dot = std::min(path.find('.', at), path.size());
      const std::string key = path.substr(at, dot - at);
      if (!walked.empty()) walked += '.';
      walked += key;
      if (!node.IsMap() || !node[key])  // const lookup: never adds the key
        return Fail(base.string()
                        .append(": ")
                        .append(walked)
                        .append(": no such key (--set ")
                        .append(set)
                        .append(")"));
      node.reset(node[key]);  // rebinds; operator= would overwrite the parent's value
      at = dot + 1;
    }
    try {
      node = YAML::Load(set.substr(eq + 1));
    } catch (const YAML::Exception& error) {
      return Fail("--set " + set + ": the value is not valid YAML: " + error.msg);
    }
  }
  return YAML::Dump(root) + "\n";
}

std::string ConfigNode::KeyPath(std::string_view key) const {
  if (path_.empty()) return std::string(key);
  if (key.empty()) return path_;
  return path_ + "." + std::string(key);
}

std::string ConfigNode::Location(const Node& at) const {
  const YAML::Mark mark = at.yaml.Mark();
  if (mark.is_null()) return source_;
  return source_ + ":" + std::to_string(mark.line + 1);
}

void ConfigNode::Throw(std::string_view key, std::string_view message) const {
  const YAML::Node& self = node_->yaml;
  // The key's own line when it is there, else this node's.
  Node at{self};
  if (!key.empty() && self.IsMap() && self[std::string(key)]) at.yaml.reset(self[std::string(key)]);
  throw ConfigError(Location(at) + ": " + KeyPath(key) + ": " + std::string(message));
}

bool ConfigNode::IsMap() const { return node_->yaml.IsMap(); }
bool ConfigNode::IsSequence() const { return node_->yaml.IsSequence(); }
std::size_t ConfigNode::Size() const { return IsSequence() ? node_->yaml.size() : 0; }
std::string ConfigNode::Dump() const { return YAML::Dump(node_->yaml); }

ConfigNode ConfigNode::Entry(std::size_t i) const {
  if (i >= Size()) Throw("", "has no entry " + std::to_string(i));
  const YAML::Node& self = node_->yaml;
  return ConfigNode(std::make_shared<const Node>(Node{self[i]}), source_,
                    path_ + "[" + std::to_string(i) + "]");
}

bool ConfigNode::Has(std::string_view key) const {
  const YAML::Node& self = node_->yaml;
  return self.IsMap() && static_cast<bool>(self[std::string(key)]);
}

ConfigNode ConfigNode::Required(std::string_view key) const {
  const YAML::Node& self = node_->yaml;
  if (!self.IsMap()) Throw("", "expected a mapping");
  YAML::Node child = self[std::string(key)];
  if (!child || child.IsNull()) Throw(key, "missing (required)");
  return ConfigNode(std::make_shared<const Node>(Node{child}), source_, KeyPath(key));
}

ConfigNode ConfigNode::Child(std::string_view key) const { return Required(key); }

std::optional<ConfigNode> ConfigNode::OptionalChild(std::string_view key) const {
  if (!Has(key)) return std::nullopt;
  return Child(key);
}

std::vector<std::string> ConfigNode::Keys() const {
  std::vector<std::string> keys;
  const YAML::Node& self = node_->yaml;
  if (!self.IsMap()) return keys;
  for (const auto& entry : self) {
    // `{[1, 2]: x}` is valid YAML but names no key; as<std::string>() would throw
    // YAML::TypedBadConversion, which ParseConfig does not turn into an error value (found by
    // tests/fuzz/config_fuzz.cc).
    if (entry.first.IsSequence() || entry.first.IsMap()) {
      throw ConfigError(Location(Node{entry.first}) + ": " + (path_.empty() ? "" : path_ + ": ") +
                        "a key must be a name, not a sequence or mapping");
    }
    keys.push_back(entry.first.as<std::string>());
  }
  return keys;
}

double ConfigNode::GetDouble(std::string_view key) const {
  const YAML::Node child = Required(key).node_->yaml;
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
  const YAML::Node child = Required(key).node_->yaml;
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
  const YAML::Node child = Required(key).node_->yaml;
  try {
    if (!child.IsScalar()) Throw(key, "expected true or false");
    return child.as<bool>();
  } catch (const YAML::BadConversion&) {
    Throw(key, "expected true or false, got '" + child.Scalar() + "'");
  }
}

std::string ConfigNode::GetString(std::string_view key) const {
  const YAML::Node child = Required(key).node_->yaml;
  if (!child.IsScalar()) Throw(key, "expected a string");
  return child.Scalar();
}

std::string ConfigNode::GetStringOr(std::string_view key, std::string fallback) const {
  return Has(key) ? GetString(key) : std::move(fallback);
}

std::vector<double> ConfigNode::GetDoubles(std::string_view key, int expected_size) const {
  const YAML::Node child = Required(key).node_->yaml;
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
      Throw(key,
            "entry " + std::to_string(i) + ": expected a number, got '" + child[i].Scalar() + "'");
    }
    if (!std::isfinite(value)) {
      Throw(key, "entry " + std::to_string(i) + ": must be finite, got " + Describe(value));
    }
    values.push_back(value);
  }
  return values;
}

std::vector<std::string> ConfigNode::GetStringsOr(std::string_view key,
                                                  std::string_view hint) const {
  std::vector<std::string> out;
  if (!Has(key)) return out;
  const YAML::Node list = node_->yaml[std::string(key)];
  if (list.IsNull()) return out;
  if (!list.IsSequence()) Throw(key, "expected a list of strings");
  for (std::size_t i = 0; i < list.size(); ++i) {
    if (!list[i].IsScalar()) {
      Throw(key, "entry " + std::to_string(i) + ": expected a string" +
                     (hint.empty() ? "" : " (" + std::string(hint) + ")"));
    }
    out.push_back(list[i].Scalar());
  }
  return out;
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

std::filesystem::path ResolveConfigPath(const std::filesystem::path& path,
                                        const std::filesystem::path& config_file) {
  if (path.is_absolute()) return path;
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) return path;
  std::filesystem::path beside = config_file.parent_path() / path;
  if (std::filesystem::exists(beside, ec)) return beside;
  return path;
}

}  // namespace triprtd::config
