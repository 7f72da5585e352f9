#pragma once
/// The launcher's system file (deploy/system/README.md): which services run, how many of each,
/// where (network namespace), with which DDS profiles. Loading validates everything that can
/// be checked before a process starts (keys, binaries, counts, names, files, namespaces), so a
/// typo costs one line of error, not ten half-started workers.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "triprtd/common/result.h"

namespace triprtd::launch {

/// What the launcher does when a service exits before the stop (README.md, "Restarts").
struct RestartPolicy {
  enum class Mode { kNever, kOnFailure };
  Mode mode = Mode::kOnFailure;  ///< services: on-failure by default; the driver: never
  int limit = 5;                 ///< restarts within `window_s`; one more exit and it has failed
  double window_s = 60.0;        ///< [s]
  int backoff_ms = 100;          ///< before the first restart of a window; doubled for each next
};
/// The longest wait before a restart, however many came before [ms].
inline constexpr int kMaxRestartBackoffMs = 5000;

/// One `services:` entry (or the `driver:`), as written, with the binary resolved.
struct ServiceSpec {
  std::string name;
  std::filesystem::path binary;      ///< absolute, executable
  int count = 1;                     ///< processes of this binary; {i} = 0..count-1
  std::vector<std::string> args;     ///< before {i}/{n} substitution
  std::string netns;                 ///< empty: the launcher's own namespace
  std::filesystem::path ip_command;  ///< iproute2's `ip`, when netns is set
  std::vector<std::string>
      extra_profiles;        ///< absolute paths before {i}/{n}, passed as --extra-profiles
  std::string profile;       ///< participant profile (the file's `profile` if not set)
  bool bundle_flags = true;  ///< append --bundle/--config (services that load the bundle)
  int domain_offset = 0;     ///< this service's domain = the system's + offset
  RestartPolicy restart;
};

struct SystemConfig {
  std::filesystem::path file;
  std::uint32_t domain = 0;
  std::string profiles;  ///< absolute path of the profiles XML
  std::string profile;
  std::string bundle;                 ///< absolute
  std::string config;                 ///< absolute
  std::vector<ServiceSpec> services;  ///< in start order
  std::optional<ServiceSpec> driver;
};

struct LoadOptions {
  std::optional<std::uint32_t>
      domain;  ///< --domain (0..232, checked by the CLI): replaces the file's
  std::optional<std::string> bundle, config;    ///< --bundle, --config: replace the file's
  std::vector<std::filesystem::path> bin_dirs;  ///< searched before PATH
  std::filesystem::path default_profiles;       ///< when the file names none
  /// --overlay: files with `services:` and/or `driver:` applied in order after the system
  /// file: a service of a name already there replaces that entry in place, a new one is
  /// appended, a driver replaces the driver. One committed system file then serves variants
  /// (a short experiment, a different recorder) without copies or text edits.
  std::vector<std::filesystem::path> overlays;
  /// --without: services (or the driver) left out by name, after the overlays.
  std::vector<std::string> without;
};

/// Reads and validates `file` (then the overlays, then --without). Relative paths (files, binaries
/// with a '/') are taken from the current directory and made absolute. Errors are one line
/// "file:line: key: message".
Result<SystemConfig> LoadSystemConfig(const std::filesystem::path& file,
                                      const LoadOptions& options);

/// One process to start: a service instance or the driver.
struct ProcessSpec {
  std::string service;
  std::string instance;  ///< "<service>_<i>"
  int index = 0;
  std::string netns;
  bool driver = false;
  /// The full command line, `ip netns exec NS` included; `{restart_suffix}` is left for
  /// ArgvForStart.
  std::vector<std::string> argv;
  RestartPolicy restart;
};

/// `argv` for the process's start number `restarts` (0: the first): `{restart_suffix}` becomes
/// "" on the first start and "-restart<N>" after, so a respawned recorder writes a file of its
/// own instead of overwriting what the one before it recorded.
std::vector<std::string> ArgvForStart(const std::vector<std::string>& argv, int restarts);

/// Every process in start order (services, then the driver), with {i}/{n} substituted and
/// the common flags appended: --profiles --profile --domain [--bundle --config] --instance
/// [--extra-profiles F]...
std::vector<ProcessSpec> ExpandProcesses(const SystemConfig& config);

/// Directories searched for service binaries when --bin-dir is not given: every folder of
/// the build tree's services/ and tools/ (where the CMake targets put them; the simulator's
/// driver is built in tools/experiment).
std::vector<std::filesystem::path> DefaultBinDirs(const std::filesystem::path& build_dir);

}  // namespace triprtd::launch
