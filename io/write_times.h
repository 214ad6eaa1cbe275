// Where the time of writing files goes: CPU time this process has spent in PNG encoding, in
// hashing batched files and in writing files through io/, summed over threads, and the bytes
// written. How `tofir dataset` reports its stage timings (docs/dataset.md).
#pragma once

#include <atomic>
#include <cstdint>

namespace tofir::io {

struct WriteTimes {
  double encode_s = 0;  // PNG encoding (io/png_io.h)
  double hash_s = 0;    // SHA-256 of batched files (io::FileBatch)
  double write_s = 0;   // writing and renaming files (io/atomic_file.h)
  uint64_t bytes = 0;   // bytes of the files written
};
WriteTimes CumulativeWriteTimes();

namespace internal {

// The process-wide counters behind CumulativeWriteTimes, in CPU nanoseconds.
struct WriteCounters {
  std::atomic<int64_t> encode_ns{0}, hash_ns{0}, write_ns{0};
  std::atomic<uint64_t> bytes{0};
};
WriteCounters& Counters();

// Adds the CPU time this thread spends from construction to destruction to a counter (CPU, not
// wall time: steady on a loaded machine, and summed correctly over parallel threads).
class ScopedCpuTimer {
 public:
  explicit ScopedCpuTimer(std::atomic<int64_t>* total);
  ~ScopedCpuTimer();
  ScopedCpuTimer(const ScopedCpuTimer&) = delete;
  ScopedCpuTimer& operator=(const ScopedCpuTimer&) = delete;

 private:
  std::atomic<int64_t>* total_;
  int64_t start_ns_;
};

}  // namespace internal
}  // namespace tofir::io
