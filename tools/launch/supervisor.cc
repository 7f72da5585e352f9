#include "supervisor.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/signalfd.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>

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
};

// Fork + exec with an error pipe (exec failures are reported, not mistaken for an early exit).
bool Supervisor::Start(ProcessRecord* p) {
  std::vector<char*> argv;
  for (std::string& a : p->spec.argv) argv.push_back(a.data());
  argv.push_back(nullptr);
  int log_fd = -1;
  if (!options_.log_dir.empty()) {
    const std::string log = (options_.log_dir / (p->spec.instance + ".log")).string();
    log_fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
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
    execv(argv[0], argv.data());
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
    pollfd fd{signal_fd_, POLLIN, 0};
    if (poll(&fd, 1, static_cast<int>(wait.count())) > 0) {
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
    SnapshotShm();
    std::vector<ProcessRecord*> exited = Reap();
    if (!exited.empty()) Status("running");
    for (ProcessRecord* p : exited) {
      if (p->spec.driver) {
        Say("driver " + Who(*p) + " finished: " + Describe(*p));
        return Event::kDriverExited;
      }
      ++failures_;
      Say("service " + Who(*p) + " exited unexpectedly: " + Describe(*p));
    }
    if (!exited.empty() && options_.on_failure == LaunchOptions::OnFailure::kStop)
      return Event::kFailure;
    if (!AnyRunning(false)) return Event::kNothingLeft;
  }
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
