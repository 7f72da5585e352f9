#include "shm_cleanup.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <system_error>

namespace triprtd::launch {
namespace {

namespace fs = std::filesystem;

constexpr const char* kShmDir = "/dev/shm/";

bool IsFastDdsLock(const std::string& name) {
  return name.starts_with("fastrtps_") && (name.ends_with("_el") || name.ends_with("_sl"));
}

// Fast DDS's own liveness test (as `fastdds shm clean`): a lock file nobody holds belongs to a
// dead owner. Our lock is dropped at close at once.
bool LockIsFree(const std::string& path) {
  const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return false;  // gone already: nothing to decide
  const bool free = flock(fd, LOCK_EX | LOCK_NB) == 0;
  close(fd);
  return free;
}

void RemoveIfPresent(const std::string& name, std::vector<std::string>* removed) {
  if (unlink((kShmDir + name).c_str()) == 0) removed->push_back(name);
}

}  // namespace

std::set<std::string> FastDdsLocksHeldBy(pid_t pid) {
  std::set<std::string> out;
  std::error_code ec;
  for (const auto& fd : fs::directory_iterator("/proc/" + std::to_string(pid) + "/fd", ec)) {
    std::error_code link_ec;
    const std::string target = fs::read_symlink(fd.path(), link_ec).string();
    if (link_ec || !target.starts_with(kShmDir)) continue;
    const std::string name = target.substr(std::string(kShmDir).size());
    if (IsFastDdsLock(name)) out.insert(name);
  }
  return out;
}

std::vector<std::string> RemoveAbandonedSegments(const std::set<std::string>& locks) {
  std::vector<std::string> removed;
  for (const std::string& lock : locks) {
    if (!IsFastDdsLock(lock) || !LockIsFree(kShmDir + lock)) continue;
    const std::string segment = lock.substr(0, lock.size() - 3);
    RemoveIfPresent(segment, &removed);
    RemoveIfPresent(lock, &removed);
    if (segment.starts_with("fastrtps_port"))
      RemoveIfPresent("sem." + segment + "_mutex", &removed);
  }
  return removed;
}

}  // namespace triprtd::launch
