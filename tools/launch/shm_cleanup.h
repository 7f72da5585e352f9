#pragma once
/// Fast DDS shared-memory leftovers of processes the launcher had to kill (DESIGN.md §5: a
/// killed participant leaves its /dev/shm files). Fast DDS 2.9 gives every segment it owns
/// (a participant's `fastrtps_<16 hex>`, a port's `fastrtps_port<N>`) a lock file, `<seg>_el`
/// (exclusive) or `<seg>_sl` (shared port), that stays flock()ed while the owner lives; ports
/// also have a semaphore `sem.<seg>_mutex`. `fastdds shm clean` removes every segment whose
/// lock nobody holds. The launcher is narrower: only segments whose lock a process it started
/// held (seen in /proc/<pid>/fd while it ran), and only once no live process holds it.

#include <sys/types.h>

#include <set>
#include <string>
#include <vector>

namespace triprtd::launch {

/// The Fast DDS lock files (`fastrtps_*_el`, `fastrtps_*_sl`) that `pid` holds open now;
/// empty if it has none or is gone.
std::set<std::string> FastDdsLocksHeldBy(pid_t pid);

/// For each lock file in `locks` that no process holds any more: removes it, its segment and
/// the port semaphore. Returns the names removed (relative to /dev/shm).
std::vector<std::string> RemoveAbandonedSegments(const std::set<std::string>& locks);

}  // namespace triprtd::launch
