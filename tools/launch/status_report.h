#pragma once
/// Where each process runs and how it ended: the table the launcher prints and the JSON it
/// writes to --status-file (rewritten atomically on every change, so a test or a monitor can
/// poll it while the system runs).

#include <sys/types.h>

#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "system_config.h"

namespace triprtd::launch {

/// One restart of a service: why, and how long it was out. Times are Unix seconds (other
/// processes' logs, e.g. a benchmark's rounds, can be lined up with them).
struct RestartRecord {
  std::string cause;   ///< how the process before it ended: "signal SIGKILL", "exit 3"
  pid_t old_pid = -1;  ///< the process that ended
  pid_t pid = -1;      ///< its replacement (-1 until started)
  double exited_unix_s = 0;
  double started_unix_s = 0;           ///< 0 until started
  std::optional<double> ready_unix_s;  ///< READY=1 from the replacement (sd_notify)
  int backoff_ms = 0;
};

/// One started (or about to be started) process and what became of it.
struct ProcessRecord {
  ProcessSpec spec;
  pid_t pid = -1;  ///< also its process group id
  std::string host;
  enum class State { kNotStarted, kRunning, kExited } state = State::kNotStarted;
  int exit_code = -1;                    ///< when it exited normally
  int signal = 0;                        ///< when a signal ended it
  bool term_sent = false;                ///< the launcher asked it to stop
  bool killed = false;                   ///< the launcher had to SIGKILL it
  std::set<std::string> shm_locks;       ///< Fast DDS lock files it was seen holding
  std::vector<std::string> shm_removed;  ///< what the launcher removed after its death
  double started_unix_s = 0;             ///< the first start
  std::optional<double> ready_unix_s;    ///< READY=1 after the first start (sd_notify)
  std::vector<RestartRecord> restarts;
  std::vector<std::string> argv;  ///< the running command line ({restart_suffix} expanded)
  bool failed = false;            ///< exited more often than its restart policy allows
};

/// "exit 3", "signal SIGKILL", "running", "not started".
std::string Describe(const ProcessRecord& p);
/// The shell convention: the exit code, or 128 + signal.
int ShellStatus(const ProcessRecord& p);

/// A fixed-width table: INSTANCE PID NETNS HOST COMMAND (only started processes).
std::string Table(const std::vector<ProcessRecord>& processes);

/// {file, host, launcher_pid, domain, profile, ..., phase, exit_code, processes: [...]}.
nlohmann::json StatusJson(const SystemConfig& config, const std::vector<ProcessRecord>& processes,
                          const std::string& phase, int exit_code);

/// Writes `json` to `file` via a temporary file and rename (readers never see half a file).
/// Errors are reported on stderr, not fatal: the system matters more than its status file.
void WriteStatusFile(const std::filesystem::path& file, const nlohmann::json& json);

}  // namespace triprtd::launch
