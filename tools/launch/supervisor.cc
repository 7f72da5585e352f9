#include "supervisor.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/signalfd.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>

#include "ready_notify.h"
#include "shm_cleanup.h"
#include "status_report.h"

namespace triprtd::launch {
namespace {

using Clock = std::chrono::steady_clock;
using State = ProcessRecord::State;

constexpr auto kPollPeriod = std::chrono::milliseconds(200);  // SHM lock snapshots, settle timer
constexpr auto kKillWait = std::chrono::seconds(3);           // SIGKILL → gone

void Say(const std::string& message) {
  std::fprintf(stderr, "triprtd_launch: %s\n", message.c_str());
}

double UnixNow() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

std::string Seconds(double s) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f s", s);
  return text;
}

// The launcher's environment with the child's own: where to say READY=1, and which start
// this is (0: the first).
std::vector<std::string> ChildEnvironment(const std::string& notify_socket, int restarts) {
  std::vector<std::string> env;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string_view entry(*e);
    if (entry.starts_with("NOTIFY_SOCKET=") || entry.starts_with("TRIPRTD_RESTART=")) continue;
    env.emplace_back(entry);
  }
  if (!notify_socket.empty()) env.push_back("NOTIFY_SOCKET=" + notify_socket);
  env.push_back("TRIPRTD_RESTART=" + std::to_string(restarts));
  return env;
}

std::string Who(const ProcessRecord& p) {
  return p.spec.instance + " (pid " + std::to_string(p.pid) + ")";
}

// Ended the way a stop request should end a process: exit 0, or our SIGTERM (by default
// action, or a handler that exits 128 + 15 as shells do).
bool StoppedCleanly(const ProcessRecord& p) {
  return p.state == State::kExited && !p.killed &&
         (p.exit_code == 0 || p.signal == SIGTERM || p.exit_code == 128 + SIGTERM);
}

class Supervisor {
 public:
  Supervisor(const SystemConfig& config, const std::vector<ProcessSpec>& specs,
             const LaunchOptions& options)
      : config_(config), options_(options) {
    char host[256] = {};
    gethostname(host, sizeof host - 1);
    for (const ProcessSpec& s : specs) {
      ProcessRecord p;
      p.spec = s;
      p.host = host;
      processes_.push_back(std::move(p));
    }
  }

  ~Supervisor() {
    if (signal_fd_ >= 0) close(signal_fd_);
  }
  Supervisor(const Supervisor&) = delete;
  Supervisor& operator=(const Supervisor&) = delete;

  int Run();

 private:
  enum class Event { kTimeout, kSignal, kFailure, kDriverExited, kNothingLeft };

  bool Start(ProcessRecord* p);
  // A service exited before the stop: restart it later, or say it failed (false).
  bool ScheduleRestart(std::size_t index);
  // Restarts whose backoff is over; false when one could not be started.
  bool RestartDue();
  void TakeNotifications();
  std::optional<Clock::time_point> NextRestart() const;
  Event Watch(std::optional<Clock::time_point> until);
  std::vector<ProcessRecord*> Reap();
  const Clock::time_point started_ = Clock::now();
  void SnapshotShm();
  bool Stop();
  void Status(const std::string& phase, int exit_code = 0) {
    nlohmann::json status = StatusJson(config_, processes_, phase, exit_code);
    if (phase == "stopped") {
      // What the run cost: the wall time since the launcher started and the CPU of every
      // process it reaped (RUSAGE_CHILDREN counts their reaped descendants too), so a benchmark
      // of a whole system needs no shell arithmetic.
      rusage children{};
      getrusage(RUSAGE_CHILDREN, &children);
      const auto seconds = [](const timeval& t) {
        return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_usec) * 1e-6;
      };
      status["wall_s"] = std::chrono::duration<double>(Clock::now() - started_).count();
      status["children_cpu_s"] = seconds(children.ru_utime) + seconds(children.ru_stime);
    }
    WriteStatusFile(options_.status_file, status);
  }
  bool AnyRunning(bool services_only) const {
    for (const ProcessRecord& p : processes_) {
      if (p.state == State::kRunning && !(services_only && p.spec.driver)) return true;
    }
    return false;
  }
  int Finish(int exit_code) {
    Status("stopped", exit_code);
    return exit_code;
  }

  const SystemConfig& config_;
  const LaunchOptions& options_;
  std::vector<ProcessRecord> processes_;
  int signal_fd_ = -1;
  int failures_ = 0;  // services that exited before the stop
  std::optional<NotifySocket> notify_;
  std::vector<std::optional<Clock::time_point>> restart_at_;  // per process: a pending restart
};

// Fork + exec with an error pipe (exec failures are reported, not mistaken for an early exit).
bool Supervisor::Start(ProcessRecord* p) {
  const int restarts = static_cast<int>(p->restarts.size());
  p->argv = ArgvForStart(p->spec.argv, restarts);
  std::vector<std::string> args = p->argv;
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::vector<std::string> env = ChildEnvironment(notify_ ? notify_->path() : "", restarts);
  std::vector<char*> envp;
  for (std::string& e : env) envp.push_back(e.data());
  envp.push_back(nullptr);
  int log_fd = -1;
  if (!options_.log_dir.empty()) {
    const std::string log = (options_.log_dir / (p->spec.instance + ".log")).string();
    // A respawned process appends: what its predecessor said before it died is the evidence.
    log_fd = open(log.c_str(), O_WRONLY | O_CREAT | O_CLOEXEC | (restarts > 0 ? O_APPEND : O_TRUNC),
                  0644);
    if (log_fd < 0) return Say("cannot open " + log + ": " + std::strerror(errno)), false;
  }
  const int null_fd = open("/dev/null", O_RDONLY | O_CLOEXEC);
  int error_pipe[2];
  if (pipe2(error_pipe, O_CLOEXEC) != 0) {
    const int error = errno;
    if (log_fd >= 0) close(log_fd);
    if (null_fd >= 0) close(null_fd);
    return Say(std::string("pipe: ") + std::strerror(error)), false;
  }
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid == 0) {
    // Only async-signal-safe calls from here to exec.
    setpgid(0, 0);  // its own group: stop signals reach its children too, Ctrl-C only us
    // Dies with the launcher, however the launcher dies; survives exec (ip netns exec too).
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);  // the launcher died before prctl
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);  // exec keeps the launcher's blocked signals
    if (null_fd >= 0) dup2(null_fd, STDIN_FILENO);
    if (log_fd >= 0) {
      dup2(log_fd, STDOUT_FILENO);
      dup2(log_fd, STDERR_FILENO);
    }
    execve(argv[0], argv.data(), envp.data());
    const int error = errno;
    [[maybe_unused]] const ssize_t n = write(error_pipe[1], &error, sizeof error);
    _exit(127);
  }
  close(error_pipe[1]);
  if (log_fd >= 0) close(log_fd);
  if (null_fd >= 0) close(null_fd);
  if (pid < 0) {
    close(error_pipe[0]);
    return Say(std::string("fork: ") + std::strerror(errno)), false;
  }
  setpgid(pid, pid);  // also here: whichever side runs first, the group exists before a kill
  p->pid = pid;
  p->state = State::kRunning;
  p->killed = false;
  p->term_sent = false;
  p->exit_code = -1;
  p->signal = 0;
  if (restarts == 0) {
    p->started_unix_s = UnixNow();
  } else {
    p->restarts.back().pid = pid;
    p->restarts.back().started_unix_s = UnixNow();
  }
  int error = 0;
  ssize_t n;
  do {
    n = read(error_pipe[0], &error, sizeof error);
  } while (n < 0 && errno == EINTR);
  close(error_pipe[0]);
  if (n > 0) {
    Say("cannot start " + p->spec.instance + ": " + p->spec.argv[0] + ": " + std::strerror(error));
    p->state = State::kExited;
    p->exit_code = 127;
    return false;
  }
  return true;
}

// Notes every started process that has exited, without reaping it: the zombie keeps its pid,
// and with it the process group id, reserved, so a later killpg cannot hit a stranger.
std::vector<ProcessRecord*> Supervisor::Reap() {
  std::vector<ProcessRecord*> exited;
  for (ProcessRecord& p : processes_) {
    if (p.state != State::kRunning) continue;
    siginfo_t info{};
    if (waitid(P_PID, static_cast<id_t>(p.pid), &info, WEXITED | WNOHANG | WNOWAIT) != 0 ||
        info.si_pid != p.pid) {
      continue;
    }
    p.state = State::kExited;
    if (info.si_code == CLD_EXITED) {
      p.exit_code = info.si_status;
    } else {
      p.signal = info.si_status;
    }
    exited.push_back(&p);
  }
  return exited;
}

void Supervisor::SnapshotShm() {
  for (ProcessRecord& p : processes_) {
    if (p.state != State::kRunning) continue;
    const std::set<std::string> held = FastDdsLocksHeldBy(p.pid);
    p.shm_locks.insert(held.begin(), held.end());
  }
}

Supervisor::Event Supervisor::Watch(std::optional<Clock::time_point> until) {
  for (;;) {
    auto wait = kPollPeriod;
    if (until) {
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(*until - Clock::now());
      if (left.count() <= 0) return Event::kTimeout;
      wait = std::min(wait, left);
    }
    if (const std::optional<Clock::time_point> next = NextRestart()) {
      wait = std::clamp(std::chrono::ceil<std::chrono::milliseconds>(*next - Clock::now()),
                        std::chrono::milliseconds(0), wait);
    }
    pollfd fds[2] = {{signal_fd_, POLLIN, 0}, {notify_ ? notify_->fd() : -1, POLLIN, 0}};
    if (poll(fds, 2, static_cast<int>(wait.count())) > 0 && (fds[0].revents & POLLIN) != 0) {
      signalfd_siginfo info{};
      bool stop = false;
      while (read(signal_fd_, &info, sizeof info) == sizeof info) {
        if (info.ssi_signo == SIGINT || info.ssi_signo == SIGTERM) {
          Say(std::string("got ") + (info.ssi_signo == SIGINT ? "SIGINT" : "SIGTERM") +
              ": stopping");
          stop = true;
        }
      }
      if (stop) return Event::kSignal;
    }
    TakeNotifications();
    SnapshotShm();
    std::vector<ProcessRecord*> exited = Reap();
    for (ProcessRecord* p : exited) {
      if (p->spec.driver) {
        Status("running");
        Say("driver " + Who(*p) + " finished: " + Describe(*p));
        return Event::kDriverExited;
      }
      ++failures_;
      Say("service " + Who(*p) + " exited unexpectedly: " + Describe(*p));
      if (options_.on_failure == LaunchOptions::OnFailure::kRestart &&
          !ScheduleRestart(static_cast<std::size_t>(p - processes_.data()))) {
        Status("running");
        return Event::kFailure;
      }
    }
    if (!exited.empty()) Status("running");
    if (!exited.empty() && options_.on_failure == LaunchOptions::OnFailure::kStop)
      return Event::kFailure;
    if (!RestartDue()) return Event::kFailure;
    if (!AnyRunning(false) && !NextRestart()) return Event::kNothingLeft;
  }
}

bool Supervisor::ScheduleRestart(std::size_t index) {
  ProcessRecord& p = processes_[index];
  const RestartPolicy& policy = p.spec.restart;
  if (policy.mode == RestartPolicy::Mode::kNever) {
    Say("service " + p.spec.instance + " is not restarted (restart: never): stopping");
    return false;
  }
  const double now = UnixNow();
  const auto in_window = std::count_if(
      p.restarts.begin(), p.restarts.end(),
      [&](const RestartRecord& r) { return now - r.exited_unix_s <= policy.window_s; });
  if (in_window >= policy.limit) {
    p.failed = true;
    Say("service " + p.spec.instance + " FAILED: it ended " + std::to_string(in_window + 1) +
        " times within " + Seconds(policy.window_s) + " (restart_limit " +
        std::to_string(policy.limit) + "), the last with " + Describe(p) + ": stopping");
    return false;
  }
  // Doubling per restart already in the window: a service that dies at once is not restarted
  // in a tight loop, one that died once long ago comes back after the base backoff.
  const int backoff = static_cast<int>(
      std::min<long>(kMaxRestartBackoffMs, static_cast<long>(policy.backoff_ms) << in_window));
  RestartRecord r;
  r.cause = Describe(p);
  r.old_pid = p.pid;
  r.exited_unix_s = now;
  r.backoff_ms = backoff;
  p.restarts.push_back(r);
  restart_at_[index] = Clock::now() + std::chrono::milliseconds(backoff);
  Say("restarting " + p.spec.instance + " in " + std::to_string(backoff) + " ms (restart " +
      std::to_string(in_window + 1) + " of " + std::to_string(policy.limit) + " within " +
      Seconds(policy.window_s) + ")");
  return true;
}

bool Supervisor::RestartDue() {
  bool started_all = true;
  for (std::size_t i = 0; i < processes_.size(); ++i) {
    if (!restart_at_[i] || *restart_at_[i] > Clock::now()) continue;
    restart_at_[i].reset();
    ProcessRecord& p = processes_[i];
    // The process before it: its group's stragglers go, then the zombie, then the shared
    // memory a signal gave it no chance to remove.
    killpg(p.pid, SIGKILL);
    waitpid(p.pid, nullptr, 0);
    if (p.signal != 0 && !p.shm_locks.empty()) {
      const std::vector<std::string> removed = RemoveAbandonedSegments(p.shm_locks);
      p.shm_removed.insert(p.shm_removed.end(), removed.begin(), removed.end());
    }
    p.shm_locks.clear();
    if (!Start(&p)) {
      p.failed = true;
      started_all = false;
      continue;
    }
    Say("restarted " + p.spec.instance + " as pid " + std::to_string(p.pid) + " (was " +
        std::to_string(p.restarts.back().old_pid) + ", " + p.restarts.back().cause + ")");
    Status("running");
  }
  return started_all;
}

std::optional<Clock::time_point> Supervisor::NextRestart() const {
  std::optional<Clock::time_point> next;
  for (const std::optional<Clock::time_point>& at : restart_at_) {
    if (at && (!next || *at < *next)) next = at;
  }
  return next;
}

void Supervisor::TakeNotifications() {
  if (!notify_) return;
  bool changed = false;
  for (const Notification& n : notify_->Receive()) {
    if (!n.ready) continue;
    // The sender is the process itself or one of its group (a shell service's helper).
    const pid_t group = getpgid(n.pid);
    for (ProcessRecord& p : processes_) {
      if (p.state != State::kRunning || (p.pid != n.pid && p.pid != group)) continue;
      const double now = UnixNow();
      if (p.restarts.empty()) {
        if (p.ready_unix_s) break;
        p.ready_unix_s = now;
      } else {
        RestartRecord& r = p.restarts.back();
        if (r.ready_unix_s) break;
        r.ready_unix_s = now;
        Say(p.spec.instance + " ready " + Seconds(now - r.started_unix_s) +
            " after its restart; out for " + Seconds(now - r.exited_unix_s) + " since " + r.cause);
      }
      changed = true;
      break;
    }
  }
  if (changed) Status("running");
}

// SIGTERM to every group in reverse start order, SIGKILL after the timeout, then reap all and
// remove the shared memory of whatever a signal ended. True if every process stopped cleanly.
bool Supervisor::Stop() {
  Status("stopping");
  for (auto p = processes_.rbegin(); p != processes_.rend(); ++p) {
    if (p->pid <= 0) continue;
    if (p->state == State::kRunning) p->term_sent = true;
    killpg(p->pid, SIGTERM);  // also a leader that is gone: its children may not be
  }
  const Clock::time_point deadline = Clock::now() + options_.stop_timeout;
  bool hurry = false;
  while (AnyRunning(false) && !hurry && Clock::now() < deadline) {
    pollfd fd{signal_fd_, POLLIN, 0};
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    if (poll(
            &fd, 1,
            static_cast<int>(
                std::min<std::chrono::milliseconds>(left, std::chrono::milliseconds(50)).count())) >
        0) {
      signalfd_siginfo info{};
      while (read(signal_fd_, &info, sizeof info) == sizeof info) {
        if (info.ssi_signo == SIGINT || info.ssi_signo == SIGTERM) hurry = true;  // a second ^C
      }
    }
    Reap();
  }
  SnapshotShm();  // the stragglers' last look, just before they die
  for (ProcessRecord& p : processes_) {
    if (p.state != State::kRunning) continue;
    p.killed = true;
    Say(Who(p) +
        (hurry ? " still running at the second stop request"
               : " did not stop within " + std::to_string(options_.stop_timeout.count()) + " ms") +
        ": SIGKILL");
  }
  // Leftover group members (children of a leader that is gone) get SIGKILL as well.
  for (ProcessRecord& p : processes_) {
    if (p.pid > 0) killpg(p.pid, SIGKILL);
  }
  const Clock::time_point kill_deadline = Clock::now() + kKillWait;
  while (AnyRunning(false) && Clock::now() < kill_deadline) {
    Reap();
    if (AnyRunning(false)) poll(nullptr, 0, 10);
  }
  bool clean = true;
  for (ProcessRecord& p : processes_) {
    if (p.pid <= 0) continue;
    if (p.state == State::kRunning) {
      Say(Who(p) + " survived SIGKILL (uninterruptible?); left running");
      clean = false;
      continue;
    }
    waitpid(p.pid, nullptr, 0);  // the zombie Reap() kept
    if (p.term_sent && !StoppedCleanly(p)) {
      clean = false;
      if (!p.killed) Say(Who(p) + " stopped with " + Describe(p));
    }
    // A signal that ended a process (our SIGKILL, a crash, SIGTERM without a handler) gave its
    // participants no chance to remove their segments.
    if (p.signal != 0 && !p.shm_locks.empty()) {
      p.shm_removed = RemoveAbandonedSegments(p.shm_locks);
      if (!p.shm_removed.empty()) {
        Say("removed " + std::to_string(p.shm_removed.size()) + " /dev/shm file(s) of " + Who(p));
      }
    }
  }
  return clean;
}

int Supervisor::Run() {
  sigset_t mask;
  sigemptyset(&mask);
  for (int s : {SIGINT, SIGTERM, SIGCHLD}) sigaddset(&mask, s);
  signal_fd_ = signalfd(-1, &mask, SFD_NONBLOCK | SFD_CLOEXEC);
  if (signal_fd_ < 0) return Say(std::string("signalfd: ") + std::strerror(errno)), kExitFailed;
  restart_at_.assign(processes_.size(), std::nullopt);
  // Readiness is reported, never required: without the socket every process still starts.
  if (Result<NotifySocket> socket = NotifySocket::Create(std::filesystem::temp_directory_path())) {
    notify_.emplace(std::move(*socket));
  } else {
    Say(socket.error().message + " (readiness of the services not measured)");
  }

  Status("starting");
  for (ProcessRecord& p : processes_) {
    if (p.spec.driver) break;
    if (!Start(&p)) {
      Stop();
      return Finish(kExitFailed);
    }
  }
  std::printf("triprtd_launch: %s: domain %u, profile %s\n%s", config_.file.c_str(), config_.domain,
              config_.profile.c_str(), Table(processes_).c_str());
  std::fflush(stdout);
  Status("running");

  Event event = Event::kTimeout;
  if (options_.settle.count() > 0) event = Watch(Clock::now() + options_.settle);
  ProcessRecord* driver =
      !processes_.empty() && processes_.back().spec.driver ? &processes_.back() : nullptr;
  if (event == Event::kTimeout && driver != nullptr) {
    if (!Start(driver)) {
      Stop();
      return Finish(kExitFailed);
    }
    std::printf("%s", Table({*driver}).c_str());
    std::fflush(stdout);
    Status("running");
  }
  if (event == Event::kTimeout) event = Watch(std::nullopt);
  const bool clean = Stop();
  if (event == Event::kDriverExited && ShellStatus(*driver) != 0)
    return Finish(ShellStatus(*driver));
  if (event == Event::kFailure || event == Event::kNothingLeft || failures_ > 0 || !clean) {
    return Finish(kExitFailed);
  }
  return Finish(kExitClean);
}

}  // namespace

int RunSystem(const SystemConfig& config, const std::vector<ProcessSpec>& processes,
              const LaunchOptions& options) {
  return Supervisor(config, processes, options).Run();
}

}  // namespace triprtd::launch
