// Progress of long work (`tofir run`, `tofir dataset`) on stderr: on a terminal one bar redrawn
// in place at most 10 times a second; otherwise plain lines, one every 10 % or 5 s, so CI logs
// stay readable. Shows done/total, the rate in the caller's unit per second, and the ETA.
#pragma once

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <mutex>
#include <string>

namespace tofir::core {

// Wall-clock seconds from `t` to now, on the steady clock (stage timings of runs and datasets).
inline double SecondsSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

class Progress {
 public:
  // `unit` names what is counted ("frames"); `out` is where it is written (nullptr: silent).
  Progress(std::string label, int64_t total, std::string unit, std::FILE* out = stderr);
  ~Progress();  // calls Finish()
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  // Thread-safe.
  void Advance(int64_t count = 1);
  // Prints the final line once (total, elapsed time, mean rate).
  void Finish();

  int64_t done() const { return done_; }
  // Units per second since construction.
  double Rate() const;

 private:
  using Clock = std::chrono::steady_clock;
  void Print(bool final_line);

  std::string label_, unit_;
  int64_t total_ = 0, done_ = 0;
  std::FILE* out_;
  bool terminal_ = false, finished_ = false;
  Clock::time_point start_, last_print_;
  int64_t last_printed_done_ = 0;
  mutable std::mutex mutex_;
};

// "1:02:03", "4:05" for a duration in seconds; "?" when not finite.
std::string FormatDuration(double seconds);

}  // namespace tofir::core
