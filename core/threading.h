// Parallel loops with a fixed thread count (the CLI's --threads). Work is split into fixed
// chunks whose results do not depend on which thread ran them, so output stays deterministic.
#pragma once

#include <cstdint>
#include <functional>

namespace tofir::core {

// Number of hardware threads (at least 1).
int HardwareThreads();

// Runs body(begin, end) over [0, n) in chunks of `grain`, on at most `threads` threads
// (threads <= 0 means all cores).
void ParallelFor(int64_t n, int64_t grain, int threads,
                 const std::function<void(int64_t begin, int64_t end)>& body);

}  // namespace tofir::core
