/// triprtd_launch: starts the whole online system from one YAML file (README.md). Exit status:
/// the driver's when it ends nonzero, 0 when everything stopped cleanly, 1 when a process
/// failed, would not start or needed SIGKILL, 2 when the file or the arguments are invalid.
#include <csignal>
#include <cstdio>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "supervisor.h"
#include "system_config.h"

#ifndef TRIPRTD_BUILD_DIR
#define TRIPRTD_BUILD_DIR "build"
#endif
#ifndef TRIPRTD_DEFAULT_DDS_PROFILES
#define TRIPRTD_DEFAULT_DDS_PROFILES "deploy/dds/profiles.xml"
#endif

namespace {

using namespace triprtd::launch;

// The options that change what the system file says: where (domain), with what (bundle, config),
// which processes (overlays, --without), and where their binaries are.
struct FileOptions {
  std::string file;
  std::optional<std::uint32_t> domain;
  std::optional<std::string> bundle, config;
  std::vector<std::string> overlays, without, bin_dirs;
};

void AddFileOptions(CLI::App& app, FileOptions* o) {
  app.add_option("system", o->file, "System file (YAML), e.g. deploy/system/loopback.yaml")
      ->required();
  app.add_option("--domain", o->domain, "DDS domain for every service (replaces the file's)")
      ->check(CLI::Range(0u, 232u));
  app.add_option("--bundle", o->bundle, "Artifact bundle for every service (replaces the file's)");
  app.add_option("--config", o->config, "Offline config for every service (replaces the file's)");
  app.add_option("--overlay", o->overlays,
                 "System-file overlay (services and/or driver) applied after the file: a service "
                 "of the same name is replaced, a new one added, the driver replaced (repeatable)")
      ->check(CLI::ExistingFile);
  app.add_option("--without", o->without, "Leave out this service or the driver (repeatable)");
  app.add_option("--bin-dir", o->bin_dirs,
                 "Folder searched for service binaries before $PATH (repeatable; default: every "
                 "folder of " TRIPRTD_BUILD_DIR "/services and " TRIPRTD_BUILD_DIR "/tools)");
}

LoadOptions ToLoadOptions(const FileOptions& o) {
  LoadOptions load;
  load.domain = o.domain;
  load.bundle = o.bundle;
  load.config = o.config;
  load.overlays.assign(o.overlays.begin(), o.overlays.end());
  load.without = o.without;
  load.default_profiles = TRIPRTD_DEFAULT_DDS_PROFILES;
  load.bin_dirs = o.bin_dirs.empty()
                      ? DefaultBinDirs(TRIPRTD_BUILD_DIR)
                      : std::vector<std::filesystem::path>(o.bin_dirs.begin(), o.bin_dirs.end());
  return load;
}

void PrintDryRun(const std::vector<ProcessSpec>& processes) {
  for (const ProcessSpec& p : processes) {
    std::printf("%-24s %-14s", p.instance.c_str(), p.netns.empty() ? "-" : p.netns.c_str());
    for (const std::string& a : p.argv) std::printf(" %s", a.c_str());
    std::printf("%s\n", p.driver ? "   [driver]" : "");
  }
}

}  // namespace

int main(int argc, char** argv) {
  // Blocked first thing: the supervisor reads them from a signalfd in its loop, so no handler
  // can run between a fork and its bookkeeping. Children unblock them before exec.
  sigset_t mask;
  sigemptyset(&mask);
  for (int s : {SIGINT, SIGTERM, SIGCHLD}) sigaddset(&mask, s);
  sigprocmask(SIG_BLOCK, &mask, nullptr);

  CLI::App app{
      "TRIP-RTD launcher: starts every service of a system file, watches them, stops them cleanly"};
  FileOptions file;
  AddFileOptions(app, &file);
  std::string on_failure = "restart";
  int settle_ms = 0, stop_timeout_ms = 5000;
  LaunchOptions options;
  bool dry_run = false;
  app.add_option("--on-failure", on_failure,
                 "When a service exits unexpectedly: restart it as its `restart:` policy says "
                 "(past the limit, or with `restart: never`, stop everything), stop everything "
                 "at once, or keep the rest running without it")
      ->check(CLI::IsMember({"restart", "stop", "keep"}))
      ->capture_default_str();
  app.add_option("--settle-ms", settle_ms,
                 "Wait after the services before starting the driver [ms]")
      ->check(CLI::Range(0, 600000))
      ->capture_default_str();
  app.add_option("--stop-timeout-ms", stop_timeout_ms, "SIGTERM → SIGKILL grace [ms]")
      ->check(CLI::Range(0, 600000))
      ->capture_default_str();
  app.add_option("--status-file", options.status_file,
                 "Write where each process runs (JSON), kept up to date");
  app.add_option("--log-dir", options.log_dir,
                 "Send each process's stdout/stderr to <dir>/<instance>.log")
      ->check(CLI::ExistingDirectory);
  app.add_flag("--dry-run", dry_run,
               "Validate the file and print the command lines; start nothing");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    if (error.get_exit_code() == 0) return app.exit(error);
    std::fprintf(stderr, "triprtd_launch: %s (see --help)\n", error.what());
    return 2;
  }
  triprtd::Result<SystemConfig> config = LoadSystemConfig(file.file, ToLoadOptions(file));
  if (!config) {
    std::fprintf(stderr, "triprtd_launch: %s\n", config.error().message.c_str());
    return 2;
  }
  const std::vector<ProcessSpec> processes = ExpandProcesses(*config);
  if (dry_run) {
    PrintDryRun(processes);
    return 0;
  }
  options.on_failure = on_failure == "keep"   ? LaunchOptions::OnFailure::kKeep
                       : on_failure == "stop" ? LaunchOptions::OnFailure::kStop
                                              : LaunchOptions::OnFailure::kRestart;
  options.settle = std::chrono::milliseconds(settle_ms);
  options.stop_timeout = std::chrono::milliseconds(stop_timeout_ms);
  return RunSystem(*config, processes, options);
}
