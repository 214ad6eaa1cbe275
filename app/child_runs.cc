#include "app/child_runs.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <map>

#include "core/error.h"
#include "core/progress.h"
#include "core/threading.h"

extern char** environ;

namespace tofir::app {
namespace {

using Clock = std::chrono::steady_clock;

// This very executable: /proc/self/exe runs it even when a rebuild has replaced the file
// since this process started (readlink would then name a deleted file).
const char* const kSelf = "/proc/self/exe";

pid_t Spawn(const ChildRun& run) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, run.log_file.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  std::vector<char*> argv;
  argv.push_back(const_cast<char*>(kSelf));
  for (const std::string& a : run.args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, kSelf, &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw core::Error(std::string("cannot start tofir: ") + std::strerror(rc));
  return pid;
}

int ExitCodeOf(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 1;
}

}  // namespace

std::string ChildOutcome::Describe() const {
  if (exit_code > 128) {
    return "killed by signal " + std::to_string(exit_code - 128) + " (" +
           strsignal(exit_code - 128) + ")";
  }
  return "exit " + std::to_string(exit_code);
}

std::vector<ChildOutcome> RunChildren(
    const std::vector<ChildRun>& runs, int jobs,
    const std::function<void(std::size_t, const ChildOutcome&)>& on_done) {
  std::vector<ChildOutcome> outcomes(runs.size());
  std::map<pid_t, std::pair<std::size_t, Clock::time_point>> running;
  std::size_t next = 0;
  while (next < runs.size() || !running.empty()) {
    while (next < runs.size() && static_cast<int>(running.size()) < std::max(1, jobs)) {
      running[Spawn(runs[next])] = {next, Clock::now()};
      ++next;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw core::Error(std::string("waiting for a child run failed: ") + std::strerror(errno));
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const auto [index, start] = it->second;
    running.erase(it);
    outcomes[index].exit_code = ExitCodeOf(status);
    outcomes[index].wall_s = core::SecondsSince(start);
    if (on_done) on_done(index, outcomes[index]);
  }
  return outcomes;
}

ChildSlots ShareCores(int jobs, int threads, std::size_t runs) {
  const int cores = core::HardwareThreads();
  ChildSlots slots;
  slots.jobs = std::clamp(jobs > 0 ? jobs : cores, 1, std::max(1, static_cast<int>(runs)));
  slots.threads = threads > 0 ? threads : std::max(1, cores / slots.jobs);
  return slots;
}

std::string FailureOf(const ChildOutcome& outcome, const std::string& log_file) {
  if (outcome.exit_code == 0) return "";
  return "tofir run failed (" + outcome.Describe() + "): " + LastErrorLine(log_file);
}

std::string LastErrorLine(const std::string& log_file) {
  std::ifstream in(log_file);
  std::string line, last, error;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    last = line;
    if (line.find("error") != std::string::npos) error = line;
  }
  return error.empty() ? last : error;
}

}  // namespace tofir::app
