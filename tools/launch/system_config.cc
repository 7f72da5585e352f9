#include "system_config.h"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <set>
#include <sstream>

#include "triprtd/config/config_node.h"

namespace triprtd::launch {
namespace {

namespace fs = std::filesystem;
using config::ConfigError;
using config::ConfigNode;

constexpr std::uint32_t kMaxDomainId = 232;      // RTPS ports 7400 + 250·domain + … fit 16 bits
constexpr const char* kNetnsDir = "/run/netns";  // where `ip netns add` puts its names

// "${VAR}" and "${VAR:-default}" from the environment, so one file serves runs whose
// namespace names or output folders differ (tests suffix them with their pid).
std::string ExpandEnv(const ConfigNode& node, std::string_view key, const std::string& text) {
  std::string out;
  for (std::size_t at = 0; at < text.size();) {
    const std::size_t open = text.find("${", at);
    if (open == std::string::npos) {
      out += text.substr(at);
      break;
    }
    const std::size_t close = text.find('}', open);
    if (close == std::string::npos) node.Throw(key, "unterminated ${ in '" + text + "'");
    out += text.substr(at, open - at);
    std::string name = text.substr(open + 2, close - open - 2);
    std::optional<std::string> fallback;
    if (const std::size_t dash = name.find(":-"); dash != std::string::npos) {
      fallback = name.substr(dash + 2);
      name.resize(dash);
    }
    const char* value = std::getenv(name.c_str());
    if (value != nullptr && *value != '\0') {
      out += value;
    } else if (fallback) {
      out += *fallback;
    } else {
      node.Throw(key,
                 "environment variable " + name + " is not set (write ${" + name + ":-default})");
    }
    at = close + 1;
  }
  return out;
}

std::string String(const ConfigNode& node, std::string_view key, std::string fallback) {
  return ExpandEnv(node, key, node.GetStringOr(key, std::move(fallback)));
}

std::vector<std::string> Strings(const ConfigNode& node, std::string_view key) {
  std::vector<std::string> out =
      node.GetStringsOr(key, "quote \"{i}\": unquoted braces are a YAML mapping");
  for (std::string& s : out) s = ExpandEnv(node, key, s);
  return out;
}

std::string ExistingFile(const ConfigNode& node, std::string_view key, const std::string& path) {
  std::error_code ec;
  const fs::path absolute = fs::absolute(path, ec);
  if (!fs::is_regular_file(absolute, ec)) {
    node.Throw(key, "file not found: " + absolute.string() +
                        (node.Has(key) ? "" : " (the default; set it here)"));
  }
  return absolute.lexically_normal().string();
}

bool IsExecutable(const fs::path& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec) && access(path.c_str(), X_OK) == 0;
}

// `name` in `dirs`, then in $PATH.
std::optional<fs::path> FindExecutable(const std::string& name, std::vector<fs::path> dirs) {
  if (const char* path = std::getenv("PATH"); path != nullptr) {
    std::istringstream parts(path);
    for (std::string dir; std::getline(parts, dir, ':');)
      dirs.emplace_back(dir.empty() ? "." : dir);
  }
  for (const fs::path& dir : dirs) {
    if (IsExecutable(dir / name)) return fs::absolute(dir / name).lexically_normal();
  }
  return std::nullopt;
}

fs::path ResolveBinary(const ConfigNode& node, const std::string& binary,
                       const LoadOptions& options) {
  if (binary.empty()) node.Throw("binary", "must not be empty");
  if (binary.find('/') != std::string::npos) {
    const fs::path absolute = fs::absolute(binary).lexically_normal();
    if (!IsExecutable(absolute))
      node.Throw("binary", "not an executable file: " + absolute.string());
    return absolute;
  }
  if (std::optional<fs::path> found = FindExecutable(binary, options.bin_dirs)) return *found;
  std::string searched;
  for (const fs::path& dir : options.bin_dirs) searched += dir.string() + ":";
  node.Throw("binary", "'" + binary + "' not found in " + (searched.empty() ? "" : searched) +
                           "$PATH (built? see --bin-dir)");
}

// A profile the services would not find is cheaper to catch here than in N processes.
void CheckProfileDefined(const ConfigNode& node, std::string_view key, const std::string& profile,
                         const std::vector<std::string>& files) {
  const std::string needle = "profile_name=\"" + profile + "\"";
  for (const std::string& file : files) {
    std::ifstream in(file);
    std::ostringstream text;
    text << in.rdbuf();
    if (text.str().find(needle) != std::string::npos) return;
  }
  std::string list;
  for (const std::string& file : files) list += (list.empty() ? "" : ", ") + file;
  node.Throw(key, "participant profile '" + profile + "' is not defined in " + list);
}

std::string Substitute(std::string text, int index, int count) {
  for (const auto& [from, to] :
       {std::pair<std::string, std::string>{"{i}", std::to_string(index)},
        std::pair<std::string, std::string>{"{n}", std::to_string(count)}}) {
    for (std::size_t at = text.find(from); at != std::string::npos;
         at = text.find(from, at + to.size())) {
      text.replace(at, from.size(), to);
    }
  }
  return text;
}

RestartPolicy ParseRestart(const ConfigNode& node) {
  RestartPolicy r;
  const std::string mode = node.GetStringOr("restart", "on-failure");
  if (mode == "never") {
    r.mode = RestartPolicy::Mode::kNever;
  } else if (mode != "on-failure") {
    node.Throw("restart", "must be never or on-failure, got '" + mode + "'");
  }
  r.limit = node.GetIntOr("restart_limit", r.limit);
  if (r.limit < 0 || r.limit > 1000)
    node.Throw("restart_limit", "must be in [0, 1000], got " + std::to_string(r.limit));
  r.window_s = node.GetDoubleOr("restart_window_s", r.window_s);
  if (!(r.window_s > 0.0) || r.window_s > 86400.0)
    node.Throw("restart_window_s", "must be in (0, 86400] s, got " + std::to_string(r.window_s));
  r.backoff_ms = node.GetIntOr("restart_backoff_ms", r.backoff_ms);
  if (r.backoff_ms < 0 || r.backoff_ms > kMaxRestartBackoffMs) {
    node.Throw("restart_backoff_ms", "must be in [0, " + std::to_string(kMaxRestartBackoffMs) +
                                         "] ms, got " + std::to_string(r.backoff_ms));
  }
  return r;
}

ServiceSpec ParseService(const ConfigNode& node, const SystemConfig& system,
                         const LoadOptions& options, bool driver) {
  if (driver) {
    // The driver's end is the run's end: it is never restarted.
    node.RejectUnknownKeys({"name", "binary", "args", "netns", "extra_profiles", "profile",
                            "bundle_flags", "domain_offset"});
  } else {
    node.RejectUnknownKeys({"name", "binary", "count", "args", "netns", "extra_profiles", "profile",
                            "bundle_flags", "domain_offset", "restart", "restart_limit",
                            "restart_window_s", "restart_backoff_ms"});
  }
  ServiceSpec s;
  s.name = node.GetString("name");
  if (s.name.empty() || s.name.find_first_of(" /\t") != std::string::npos) {
    node.Throw("name", "must be a non-empty word (it names the instances and log files)");
  }
  s.binary = ResolveBinary(node, ExpandEnv(node, "binary", node.GetString("binary")), options);
  if (!driver) {
    // A number, or "${VAR:-default}" so one file serves several process counts (the latency
    // table's configurations).
    const std::string count = ExpandEnv(node, "count", node.GetStringOr("count", "1"));
    std::size_t used = 0;
    try {
      s.count = std::stoi(count, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != count.size())
      node.Throw("count", "must be an integer, got '" + count + "'");
    if (s.count < 1) node.Throw("count", "must be >= 1, got " + std::to_string(s.count));
  }
  s.args = Strings(node, "args");
  if (driver) {
    s.restart.mode = RestartPolicy::Mode::kNever;
  } else {
    s.restart = ParseRestart(node);
  }
  s.bundle_flags = node.GetBoolOr("bundle_flags", true);
  // A second domain splits the system, e.g. the workers behind a fault-injecting bridge.
  s.domain_offset = node.GetIntOr("domain_offset", 0);
  if (s.domain_offset < 0 ||
      system.domain + static_cast<std::uint32_t>(s.domain_offset) > kMaxDomainId) {
    node.Throw("domain_offset", "domain " + std::to_string(system.domain) + " + " +
                                    std::to_string(s.domain_offset) + " must be in [0, " +
                                    std::to_string(kMaxDomainId) + "]");
  }
  s.netns = String(node, "netns", "");
  if (!s.netns.empty()) {
    // sbin is not on every PATH (ctest's, sudo's); iproute2 lives there.
    const std::optional<fs::path> ip = FindExecutable("ip", {"/usr/sbin", "/sbin"});
    if (!ip)
      node.Throw("netns",
                 "needs the 'ip' command (iproute2), not found in /usr/sbin, /sbin or $PATH");
    s.ip_command = *ip;
    std::error_code ec;
    if (!fs::exists(fs::path(kNetnsDir) / s.netns, ec)) {
      node.Throw("netns", "network namespace '" + s.netns + "' does not exist (" + kNetnsDir +
                              "; create it with deploy/netns/netns.sh up)");
    }
  }
  // {i} and {n} as in args: a file per instance, e.g. each worker's DDS Security identity
  // (deploy/security). Every instance's file must exist and define the profile.
  for (const std::string& file : Strings(node, "extra_profiles")) {
    for (int i = 0; i < s.count; ++i)
      (void)ExistingFile(node, "extra_profiles", Substitute(file, i, s.count));
    s.extra_profiles.push_back(fs::absolute(file).lexically_normal().string());
  }
  s.profile = String(node, "profile", "");
  if (s.profile.empty()) s.profile = system.profile;
  for (int i = 0; i < s.count; ++i) {
    std::vector<std::string> files{system.profiles};
    for (const std::string& file : s.extra_profiles) files.push_back(Substitute(file, i, s.count));
    CheckProfileDefined(node, node.Has("profile") ? "profile" : "name", s.profile, files);
  }
  return s;
}

// `list`'s entries into c.services: a name already there is a duplicate in the system file
// itself, and replaces the entry in place in an overlay.
void AddServices(const ConfigNode& list, SystemConfig& c, const LoadOptions& options,
                 bool replace) {
  if (!list.IsSequence()) list.Throw("", "expected a list of services");
  std::set<std::string> seen;
  for (std::size_t i = 0; i < list.Size(); ++i) {
    const ConfigNode entry = list.Entry(i);
    if (!entry.IsMap()) entry.Throw("", "expected a mapping with name and binary");
    ServiceSpec s = ParseService(entry, c, options, false);
    if (!seen.insert(s.name).second) entry.Throw("name", "duplicate service name '" + s.name + "'");
    if (c.driver && c.driver->name == s.name)
      entry.Throw("name", "duplicate name '" + s.name + "' (also the driver)");
    const auto same = std::find_if(c.services.begin(), c.services.end(),
                                   [&](const ServiceSpec& o) { return o.name == s.name; });
    if (same == c.services.end()) {
      c.services.push_back(std::move(s));
    } else if (replace) {
      *same = std::move(s);
    } else {
      entry.Throw("name", "duplicate service name '" + s.name + "'");
    }
  }
}

void SetDriver(const ConfigNode& node, SystemConfig& c, const LoadOptions& options) {
  if (!node.IsMap()) node.Throw("", "expected a mapping with name and binary");
  ServiceSpec s = ParseService(node, c, options, true);
  for (const ServiceSpec& service : c.services) {
    if (service.name == s.name)
      node.Throw("name", "duplicate name '" + s.name + "' (also a service)");
  }
  c.driver = std::move(s);
}

void ApplyOverlay(const fs::path& file, SystemConfig& c, const LoadOptions& options) {
  Result<ConfigNode> overlay = ConfigNode::LoadFile(file);
  if (!overlay) throw ConfigError(overlay.error().message);
  if (!overlay->IsMap()) {
    throw ConfigError(file.string() + ": an overlay is a mapping with services and/or driver");
  }
  overlay->RejectUnknownKeys({"services", "driver"});
  if (std::optional<ConfigNode> list = overlay->OptionalChild("services")) {
    AddServices(*list, c, options, /*replace=*/true);
  }
  if (std::optional<ConfigNode> driver = overlay->OptionalChild("driver")) {
    SetDriver(*driver, c, options);
  }
}

void Remove(const std::string& name, SystemConfig& c) {
  if (c.driver && c.driver->name == name) {
    c.driver.reset();
    return;
  }
  const auto erased =
      std::erase_if(c.services, [&](const ServiceSpec& s) { return s.name == name; });
  if (erased > 0) return;
  std::string names;
  for (const ServiceSpec& s : c.services) names += (names.empty() ? "" : ", ") + s.name;
  if (c.driver) names += (names.empty() ? "" : ", ") + c.driver->name + " (driver)";
  throw ConfigError(c.file.string() + ": --without " + name +
                    ": no service or driver of that name (there are: " + names + ")");
}

ProcessSpec Expand(const SystemConfig& c, const ServiceSpec& s, int index, bool driver) {
  ProcessSpec p;
  p.service = s.name;
  p.instance = s.name + "_" + std::to_string(index);
  p.index = index;
  p.netns = s.netns;
  p.driver = driver;
  p.restart = s.restart;
  // `ip netns exec` execs the command in place (no fork), so the pid is the service's own.
  if (!s.netns.empty()) p.argv = {s.ip_command.string(), "netns", "exec", s.netns};
  p.argv.push_back(s.binary.string());
  for (const std::string& arg : s.args) p.argv.push_back(Substitute(arg, index, s.count));
  p.argv.insert(p.argv.end(),
                {"--profiles", c.profiles, "--profile", s.profile, "--domain",
                 std::to_string(c.domain + static_cast<std::uint32_t>(s.domain_offset))});
  if (s.bundle_flags) p.argv.insert(p.argv.end(), {"--bundle", c.bundle, "--config", c.config});
  p.argv.insert(p.argv.end(), {"--instance", p.instance});
  for (const std::string& file : s.extra_profiles) {
    p.argv.push_back("--extra-profiles");
    p.argv.push_back(Substitute(file, index, s.count));
  }
  return p;
}

}  // namespace

Result<SystemConfig> LoadSystemConfig(const fs::path& file, const LoadOptions& options) {
  Result<ConfigNode> root = ConfigNode::LoadFile(file);
  if (!root) return std::unexpected(root.error());
  return config::ParseConfig([&]() -> SystemConfig {
    SystemConfig c;
    c.file = file;
    if (!root->IsMap())
      throw ConfigError(file.string() + ": expected a mapping with a services list");
    root->RejectUnknownKeys(
        {"domain", "profiles", "profile", "bundle", "config", "services", "driver"});
    if (options.domain) {
      c.domain = *options.domain;
    } else {
      const int domain = root->GetInt("domain");
      if (domain < 0 || domain > static_cast<int>(kMaxDomainId)) {
        root->Throw("domain", "must be in [0, " + std::to_string(kMaxDomainId) + "], got " +
                                  std::to_string(domain));
      }
      c.domain = static_cast<std::uint32_t>(domain);
    }
    c.profiles = ExistingFile(*root, "profiles",
                              String(*root, "profiles", options.default_profiles.string()));
    c.profile = String(*root, "profile", "loopback_udp");
    c.bundle =
        fs::absolute(options.bundle ? *options.bundle : String(*root, "bundle", "out/bundle"))
            .lexically_normal()
            .string();
    std::error_code ec;
    if (!fs::is_directory(c.bundle, ec)) {
      root->Throw("bundle",
                  "not a directory: " + c.bundle + " (build it with triprtd_offline, or --bundle)");
    }
    c.config = ExistingFile(
        *root, "config",
        options.config ? *options.config : String(*root, "config", "deploy/config/offline.yaml"));

    const ConfigNode list = root->Child("services");
    if (list.Size() == 0) list.Throw("", "expected a non-empty list");
    AddServices(list, c, options, /*replace=*/false);
    if (std::optional<ConfigNode> driver = root->OptionalChild("driver"))
      SetDriver(*driver, c, options);
    for (const fs::path& overlay : options.overlays) ApplyOverlay(overlay, c, options);
    for (const std::string& name : options.without) Remove(name, c);
    if (c.services.empty())
      throw ConfigError(file.string() + ": --without left no service to start");
    return c;
  });
}

std::vector<ProcessSpec> ExpandProcesses(const SystemConfig& config) {
  std::vector<ProcessSpec> out;
  for (const ServiceSpec& s : config.services) {
    for (int i = 0; i < s.count; ++i) out.push_back(Expand(config, s, i, false));
  }
  if (config.driver) out.push_back(Expand(config, *config.driver, 0, true));
  return out;
}

std::vector<std::string> ArgvForStart(const std::vector<std::string>& argv, int restarts) {
  static constexpr std::string_view kToken = "{restart_suffix}";
  const std::string suffix = restarts == 0 ? "" : "-restart" + std::to_string(restarts);
  std::vector<std::string> out = argv;
  for (std::string& a : out) {
    for (std::size_t at = a.find(kToken); at != std::string::npos;
         at = a.find(kToken, at + suffix.size())) {
      a.replace(at, kToken.size(), suffix);
    }
  }
  return out;
}

std::vector<fs::path> DefaultBinDirs(const fs::path& build_dir) {
  std::vector<fs::path> dirs;
  std::error_code ec;
  // The services, and the drivers built beside the tools they belong to (tools/experiment's
  // triprtd_simulator).
  for (const char* tree : {"services", "tools"}) {
    for (const auto& entry : fs::directory_iterator(build_dir / tree, ec)) {
      if (entry.is_directory(ec) && entry.path().filename() != "CMakeFiles")
        dirs.push_back(entry.path());
    }
  }
  std::sort(dirs.begin(), dirs.end());
  return dirs;
}

}  // namespace triprtd::launch
