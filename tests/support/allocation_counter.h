#pragma once
/// Counts heap allocations made by this process, for the benchmarks' and tests' "allocations
/// per call" figures: link allocation_counter.cc into the executable (it interposes glibc's
/// malloc family, which operator new and Eigen's aligned allocations go through) and read the
/// count around the call. Thread-safe (one atomic counter); counts every thread.

#include <cstdint>

namespace triprtd::testing {

/// Allocations since the process started.
std::uint64_t AllocationCount();

}  // namespace triprtd::testing
