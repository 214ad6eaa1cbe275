#include "io/write_times.h"

#include <ctime>

namespace tofir::io {
namespace internal {
namespace {

int64_t ThreadCpuNs() {
  timespec t = {};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<int64_t>(t.tv_sec) * 1000000000 + t.tv_nsec;
}

}  // namespace

WriteCounters& Counters() {
  static WriteCounters counters;
  return counters;
}

ScopedCpuTimer::ScopedCpuTimer(std::atomic<int64_t>* total)
    : total_(total), start_ns_(ThreadCpuNs()) {}

ScopedCpuTimer::~ScopedCpuTimer() { *total_ += ThreadCpuNs() - start_ns_; }

}  // namespace internal

WriteTimes CumulativeWriteTimes() {
  const internal::WriteCounters& c = internal::Counters();
  WriteTimes t;
  t.encode_s = static_cast<double>(c.encode_ns.load()) * 1e-9;
  t.hash_s = static_cast<double>(c.hash_ns.load()) * 1e-9;
  t.write_s = static_cast<double>(c.write_ns.load()) * 1e-9;
  t.bytes = c.bytes.load();
  return t;
}

}  // namespace tofir::io
