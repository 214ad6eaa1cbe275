// Runs `tofir` subcommands as child processes, a few at a time (`tofir test` and `tofir sweep`):
// each child is the same executable, so a run that crashes or runs out of memory fails alone
// and is reported, and every run is exactly what `tofir run` would write on its own.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace tofir::app {

struct ChildRun {
  std::vector<std::string> args;  // after the executable: {"run", SCENARIO, "--out", DIR, ...}
  std::string log_file;           // the child's stdout and stderr
};

struct ChildOutcome {
  int exit_code = 0;  // the child's, or 128 + signal when a signal ended it
  double wall_s = 0;
  // "exit 2", "killed by signal 9 (Killed)".
  std::string Describe() const;
};

// Runs every child, at most `jobs` at once, and returns their outcomes in the order given;
// `on_done(i, outcome)` is called as each one ends (on this thread). core::Error when a child
// cannot be started.
std::vector<ChildOutcome> RunChildren(
    const std::vector<ChildRun>& runs, int jobs,
    const std::function<void(std::size_t, const ChildOutcome&)>& on_done);

// How many children run at once, and with how many threads each.
struct ChildSlots {
  int jobs = 1;
  int threads = 1;
};
// `jobs` children at once (0: one per core), at most one per run and at least one; `threads`
// each (0: the cores shared among the jobs, at least one).
ChildSlots ShareCores(int jobs, int threads, std::size_t runs);

// Why a child run failed: "tofir run failed (exit 2): <its error line>"; "" when it exited 0.
std::string FailureOf(const ChildOutcome& outcome, const std::string& log_file);

// The last line of a child's log that says "error" (the one-line error of a failed run), or
// its last line.
std::string LastErrorLine(const std::string& log_file);

}  // namespace tofir::app
