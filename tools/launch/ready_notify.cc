#include "ready_notify.h"

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <sstream>
#include <system_error>

namespace triprtd::launch {

bool SaysReady(const std::string& message) {
  std::istringstream lines(message);
  for (std::string line; std::getline(lines, line);) {
    if (line == "READY=1") return true;
  }
  return false;
}

Result<NotifySocket> NotifySocket::Create(const std::filesystem::path& parent) {
  std::string dir = (parent / "triprtd_launch_XXXXXX").string();
  if (mkdtemp(dir.data()) == nullptr) {
    return Fail("notify socket: mkdtemp " + dir + ": " + std::strerror(errno));
  }
  const std::string path = dir + "/notify";
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  if (path.size() >= sizeof address.sun_path) {
    rmdir(dir.c_str());
    return Fail("notify socket: path too long: " + path);
  }
  std::memcpy(address.sun_path, path.c_str(), path.size() + 1);
  const int fd = socket(AF_UNIX, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  const int on = 1;
  if (fd < 0 || setsockopt(fd, SOL_SOCKET, SO_PASSCRED, &on, sizeof on) != 0 ||
      bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
    const int error = errno;
    if (fd >= 0) close(fd);
    rmdir(dir.c_str());
    return Fail("notify socket " + path + ": " + std::strerror(error));
  }
  return NotifySocket(fd, dir, path);
}

NotifySocket::NotifySocket(NotifySocket&& other) noexcept
    : fd_(other.fd_), dir_(std::move(other.dir_)), path_(std::move(other.path_)) {
  other.fd_ = -1;
  other.dir_.clear();
  other.path_.clear();
}

NotifySocket::~NotifySocket() {
  if (fd_ >= 0) close(fd_);
  if (!path_.empty()) unlink(path_.c_str());
  if (!dir_.empty()) rmdir(dir_.c_str());
}

std::vector<Notification> NotifySocket::Receive() {
  std::vector<Notification> out;
  for (;;) {
    char text[4096];
    alignas(cmsghdr) char control[CMSG_SPACE(sizeof(ucred))];
    iovec io{text, sizeof text - 1};
    msghdr message{};
    message.msg_iov = &io;
    message.msg_iovlen = 1;
    message.msg_control = control;
    message.msg_controllen = sizeof control;
    const ssize_t n = recvmsg(fd_, &message, MSG_DONTWAIT | MSG_CMSG_CLOEXEC);
    if (n < 0) {
      if (errno == EINTR) continue;
      break;  // EAGAIN: nothing more
    }
    Notification note;
    for (cmsghdr* c = CMSG_FIRSTHDR(&message); c != nullptr; c = CMSG_NXTHDR(&message, c)) {
      if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SCM_CREDENTIALS) {
        ucred credentials{};
        std::memcpy(&credentials, CMSG_DATA(c), sizeof credentials);
        note.pid = credentials.pid;
      }
    }
    note.ready = SaysReady(std::string(text, static_cast<std::size_t>(n)));
    if (note.pid > 0) out.push_back(note);
  }
  return out;
}

}  // namespace triprtd::launch
