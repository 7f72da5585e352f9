/// A stand-in service for the launcher's restart tests: says READY=1 over sd_notify (as
/// services/common/readiness.cc does), then waits for SIGTERM and exits 0.
#include <systemd/sd-daemon.h>

#include <csignal>
#include <cstdio>

int main() {
  sigset_t mask;
  sigemptyset(&mask);
  sigaddset(&mask, SIGTERM);
  sigaddset(&mask, SIGINT);
  sigprocmask(SIG_BLOCK, &mask, nullptr);
  const int sent = sd_notify(0, "READY=1");
  std::printf("ready_standin: sd_notify returned %d\n", sent);
  std::fflush(stdout);
  int signal = 0;
  sigwait(&mask, &signal);
  return 0;
}
