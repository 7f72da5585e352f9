#pragma once
/// The receiving end of the sd_notify protocol (sd_notify(3), "NOTIFY_SOCKET"): the launcher
/// listens on a Unix datagram socket whose path its children get in $NOTIFY_SOCKET; a service
/// sends "READY=1" when it serves (services/common/readiness.cc, AnnounceReady), and the kernel
/// attaches the sender's pid (SO_PASSCRED), so no message can speak for another process.

#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

#include "triprtd/common/result.h"

namespace triprtd::launch {

struct Notification {
  pid_t pid = -1;      ///< the sender, from its credentials
  bool ready = false;  ///< the message had READY=1 among its newline-separated assignments
};

class NotifySocket {
 public:
  /// Binds a socket in a fresh private folder under `parent` (a path, not an abstract name:
  /// services in other network namespaces reach it too).
  static Result<NotifySocket> Create(const std::filesystem::path& parent);
  ~NotifySocket();
  NotifySocket(NotifySocket&& other) noexcept;
  NotifySocket& operator=(NotifySocket&&) = delete;
  NotifySocket(const NotifySocket&) = delete;
  NotifySocket& operator=(const NotifySocket&) = delete;

  int fd() const { return fd_; }
  const std::string& path() const { return path_; }
  /// Every datagram waiting now (non-blocking).
  std::vector<Notification> Receive();

 private:
  NotifySocket(int fd, std::string dir, std::string path)
      : fd_(fd), dir_(std::move(dir)), path_(std::move(path)) {}
  int fd_ = -1;
  std::string dir_, path_;
};

/// True when `message` (sd_notify's "KEY=VALUE\n…") holds READY=1.
bool SaysReady(const std::string& message);

}  // namespace triprtd::launch
