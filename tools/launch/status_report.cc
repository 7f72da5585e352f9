#include "status_report.h"

#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

namespace triprtd::launch {
namespace {

std::string SignalName(int signal) {
  const char* abbrev = sigabbrev_np(signal);
  return abbrev != nullptr ? std::string("SIG") + abbrev : std::to_string(signal);
}

std::string Join(const std::vector<std::string>& words) {
  std::string out;
  for (const std::string& w : words) {
    if (!out.empty()) out += ' ';
    // Quote what a shell would split, so the line can be pasted to rerun one process.
    const bool plain = !w.empty() && w.find_first_of(" \t\"'$\\*?;&|<>(){}") == std::string::npos;
    if (plain) {
      out += w;
      continue;
    }
    out += '\'';
    for (char c : w) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    out += '\'';
  }
  return out;
}

const char* StateName(ProcessRecord::State s) {
  switch (s) {
    case ProcessRecord::State::kNotStarted: return "not_started";
    case ProcessRecord::State::kRunning: return "running";
    case ProcessRecord::State::kExited: return "exited";
  }
  return "?";
}

const std::vector<std::string>& CommandOf(const ProcessRecord& p) {
  return p.argv.empty() ? p.spec.argv : p.argv;
}

nlohmann::json Optional(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

nlohmann::json RestartPolicyJson(const RestartPolicy& r) {
  return {{"restart", r.mode == RestartPolicy::Mode::kNever ? "never" : "on-failure"},
          {"limit", r.limit},
          {"window_s", r.window_s},
          {"backoff_ms", r.backoff_ms}};
}

// Each restart with what a monitor wants from it: the outage (death → the replacement ready)
// and the replacement's own time to ready (its start → ready).
nlohmann::json RestartsJson(const std::vector<RestartRecord>& restarts) {
  nlohmann::json list = nlohmann::json::array();
  for (const RestartRecord& r : restarts) {
    nlohmann::json j{{"cause", r.cause},
                     {"old_pid", r.old_pid},
                     {"pid", r.pid},
                     {"exited_unix_s", r.exited_unix_s},
                     {"started_unix_s", r.started_unix_s > 0 ? nlohmann::json(r.started_unix_s)
                                                             : nlohmann::json(nullptr)},
                     {"ready_unix_s", Optional(r.ready_unix_s)},
                     {"backoff_ms", r.backoff_ms},
                     {"time_to_ready_s", nullptr},
                     {"outage_s", nullptr}};
    if (r.ready_unix_s) {
      j["time_to_ready_s"] = *r.ready_unix_s - r.started_unix_s;
      j["outage_s"] = *r.ready_unix_s - r.exited_unix_s;
    }
    list.push_back(std::move(j));
  }
  return list;
}

}  // namespace

std::string Describe(const ProcessRecord& p) {
  switch (p.state) {
    case ProcessRecord::State::kNotStarted: return "not started";
    case ProcessRecord::State::kRunning: return "running";
    case ProcessRecord::State::kExited:
      return p.signal != 0 ? "signal " + SignalName(p.signal)
                           : "exit " + std::to_string(p.exit_code);
  }
  return "?";
}

int ShellStatus(const ProcessRecord& p) { return p.signal != 0 ? 128 + p.signal : p.exit_code; }

std::string Table(const std::vector<ProcessRecord>& processes) {
  std::size_t width = 8;
  for (const ProcessRecord& p : processes) width = std::max(width, p.spec.instance.size());
  std::ostringstream out;
  char line[512];
  std::snprintf(line, sizeof line, "  %-*s %8s  %-14s %-16s %s\n", static_cast<int>(width),
                "INSTANCE", "PID", "NETNS", "HOST", "COMMAND");
  out << line;
  for (const ProcessRecord& p : processes) {
    if (p.state == ProcessRecord::State::kNotStarted) continue;
    std::snprintf(line, sizeof line, "  %-*s %8d  %-14s %-16s ", static_cast<int>(width),
                  p.spec.instance.c_str(), static_cast<int>(p.pid),
                  p.spec.netns.empty() ? "-" : p.spec.netns.c_str(), p.host.c_str());
    out << line << Join(CommandOf(p)) << (p.spec.driver ? "   [driver]" : "") << "\n";
  }
  return out.str();
}

nlohmann::json StatusJson(const SystemConfig& config, const std::vector<ProcessRecord>& processes,
                          const std::string& phase, int exit_code) {
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  nlohmann::json list = nlohmann::json::array();
  for (const ProcessRecord& p : processes) {
    nlohmann::json j{{"service", p.spec.service},
                     {"instance", p.spec.instance},
                     {"index", p.spec.index},
                     {"driver", p.spec.driver},
                     {"pid", p.pid},
                     {"netns", p.spec.netns},
                     {"host", p.host},
                     {"command", CommandOf(p)},
                     {"command_line", Join(CommandOf(p))},
                     {"state", StateName(p.state)},
                     {"exit_code", nullptr},
                     {"signal", nullptr},
                     {"killed", p.killed},
                     {"shm_removed", p.shm_removed},
                     {"restart_policy", RestartPolicyJson(p.spec.restart)},
                     {"started_unix_s", p.started_unix_s},
                     {"ready_unix_s", Optional(p.ready_unix_s)},
                     {"time_to_ready_s", nullptr},
                     {"restarts", RestartsJson(p.restarts)},
                     {"failed", p.failed}};
    if (p.ready_unix_s) j["time_to_ready_s"] = *p.ready_unix_s - p.started_unix_s;
    if (p.state == ProcessRecord::State::kExited) {
      if (p.signal != 0) {
        j["signal"] = SignalName(p.signal);
      } else {
        j["exit_code"] = p.exit_code;
      }
    }
    list.push_back(std::move(j));
  }
  nlohmann::json status{{"file", config.file.string()},
                        {"host", host},
                        {"launcher_pid", static_cast<int>(getpid())},
                        {"domain", config.domain},
                        {"profiles", config.profiles},
                        {"profile", config.profile},
                        {"bundle", config.bundle},
                        {"config", config.config},
                        {"phase", phase},
                        {"exit_code", nullptr},
                        {"processes", std::move(list)}};
  if (phase == "stopped") status["exit_code"] = exit_code;
  return status;
}

void WriteStatusFile(const std::filesystem::path& file, const nlohmann::json& json) {
  if (file.empty()) return;
  const std::filesystem::path tmp = file.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out << json.dump(2) << "\n";
    if (!out) {
      std::fprintf(stderr, "triprtd_launch: cannot write %s\n", tmp.c_str());
      return;
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec)
    std::fprintf(stderr, "triprtd_launch: cannot write %s: %s\n", file.c_str(),
                 ec.message().c_str());
}

}  // namespace triprtd::launch
