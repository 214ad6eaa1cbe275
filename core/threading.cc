#include "core/threading.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <map>
#include <memory>
#include <mutex>
#include <thread>
#include <utility>

namespace tofir::core {

namespace {

// Every arena made, one per calling thread and thread count, owned here: a new arena per call
// costs its setup and the workers' wake-up every time (frames run dozens of loops), so arenas are
// kept. The registry is a function-local static made on first use, after TBB's own statics, so it
// is destroyed at exit before them and no arena outlives TBB or leaks.
class ArenaRegistry {
 public:
  tbb::task_arena& For(std::thread::id thread, int threads) {
    const std::lock_guard<std::mutex> lock(mutex_);
    std::unique_ptr<tbb::task_arena>& arena = arenas_[{thread, threads}];
    if (arena == nullptr) arena = std::make_unique<tbb::task_arena>(threads);
    return *arena;
  }

 private:
  std::mutex mutex_;
  std::map<std::pair<std::thread::id, int>, std::unique_ptr<tbb::task_arena>> arenas_;
};

// The calling thread's arena of `threads` threads.
tbb::task_arena& ArenaFor(int threads) {
  static ArenaRegistry registry;
  return registry.For(std::this_thread::get_id(), threads);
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
