#include "triprtd/transport/stop_signal.h"

#include <cerrno>
#include <csignal>
#include <cstring>
#include <string>

#include <fcntl.h>
#include <unistd.h>

namespace triprtd::transport {

namespace {

// Process-wide: a signal handler cannot reach an object. Guarded by g_installed.
std::atomic<bool> g_installed{false};
int g_pipe[2] = {-1, -1};
struct sigaction g_previous_int {};
struct sigaction g_previous_term {};

// Byte 0 tells the watcher to exit; a signal writes its number (SIGINT = 2, SIGTERM = 15).
constexpr unsigned char kExitByte = 0;

extern "C" void OnStopSignal(int signal_number) {
  const int saved_errno = errno;
  const unsigned char byte = static_cast<unsigned char>(signal_number);
  [[maybe_unused]] const ssize_t n =
      write(g_pipe[1], &byte, 1);  // non-blocking; a full pipe is fine
  errno = saved_errno;
}

void ClosePipe() {
  for (int& fd : g_pipe) {
    if (fd >= 0) close(fd);
    fd = -1;
  }
}

}  // namespace

Result<std::unique_ptr<StopSignal>> StopSignal::Install() {
  if (g_installed.exchange(true)) return Fail("StopSignal: already installed in this process");
  if (pipe2(g_pipe, O_CLOEXEC) != 0) {
    g_installed = false;
    return Fail(std::string("StopSignal: pipe2 failed: ") + std::strerror(errno));
  }
  fcntl(g_pipe[1], F_SETFL, O_NONBLOCK);  // the handler must never block
  struct sigaction action {};
  action.sa_handler = OnStopSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  if (sigaction(SIGINT, &action, &g_previous_int) != 0 ||
      sigaction(SIGTERM, &action, &g_previous_term) != 0) {
    const std::string error = std::strerror(errno);
    sigaction(SIGINT, &g_previous_int, nullptr);
    ClosePipe();
    g_installed = false;
    return Fail("StopSignal: sigaction failed: " + error);
  }
  std::unique_ptr<StopSignal> stop(new StopSignal());
  stop->watcher_ = std::thread([s = stop.get()] { s->Watch(); });
  return stop;
}

StopSignal::~StopSignal() {
  sigaction(SIGINT, &g_previous_int, nullptr);
  sigaction(SIGTERM, &g_previous_term, nullptr);
  const unsigned char byte = kExitByte;
  while (write(g_pipe[1], &byte, 1) < 0 && errno == EINTR) {
  }
  if (watcher_.joinable()) watcher_.join();
  ClosePipe();
  g_installed = false;
}

void StopSignal::Watch() {
  for (;;) {
    unsigned char byte = 0;
    const ssize_t n = read(g_pipe[0], &byte, 1);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0 || byte == kExitByte) return;
    Set(byte);
  }
}

void StopSignal::Set(int signal_number) {
  {
    std::lock_guard lock(mutex_);
    if (!stop_) signal_ = signal_number;
    stop_ = true;
  }
  stopped_.notify_all();
}

bool StopSignal::WaitFor(std::chrono::nanoseconds timeout) {
  std::unique_lock lock(mutex_);
  return stopped_.wait_for(lock, timeout, [&] { return stop_.load(); });
}

void StopSignal::Wait() {
  std::unique_lock lock(mutex_);
  stopped_.wait(lock, [&] { return stop_.load(); });
}

void StopSignal::RequestStop() { Set(0); }

}  // namespace triprtd::transport
