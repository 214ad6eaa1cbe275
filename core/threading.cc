#include "core/threading.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <map>
#include <thread>

namespace tofir::core {

namespace {

// The calling thread's arena of `threads` threads, made on first use and kept: a new arena per
// call costs its setup and the workers' wake-up every time (frames run dozens of loops). Kept
// for the process' life on purpose, so that no arena is torn down after TBB's own shutdown.
tbb::task_arena& ArenaFor(int threads) {
  thread_local std::map<int, tbb::task_arena*> arenas;
  tbb::task_arena*& arena = arenas[threads];
  if (arena == nullptr) arena = new tbb::task_arena(threads);
  return *arena;
}

}  // namespace

int HardwareThreads() { return std::max(1u, std::thread::hardware_concurrency()); }

void ParallelFor(int64_t n, int64_t grain, int threads,
                 const std::function<void(int64_t, int64_t)>& body) {
  if (n <= 0) return;
  grain = std::max<int64_t>(1, grain);
  const int t = threads <= 0 ? HardwareThreads() : threads;
  if (t == 1 || n <= grain) {
    body(0, n);
    return;
  }
  ArenaFor(t).execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<int64_t>(0, n, grain),
        [&](const tbb::blocked_range<int64_t>& r) { body(r.begin(), r.end()); },
        tbb::simple_partitioner());
  });
}

}  // namespace tofir::core
