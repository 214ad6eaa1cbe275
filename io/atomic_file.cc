#include "io/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <random>

#include "core/error.h"
#include "core/input_file.h"
#include "io/write_times.h"

namespace tofir::io {
namespace {

[[noreturn]] void FailWrite(const std::string& path, const std::string& reason) {
  throw core::Error(core::Location{path, 0, 0}, "cannot write file: " + reason);
}

void CreateParentFolders(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path target(path);
  if (!target.has_parent_path()) return;
  std::error_code ec;
  fs::create_directories(target.parent_path(), ec);
  if (ec)
    FailWrite(path, "cannot create folder " + target.parent_path().string() + ": " + ec.message());
}

// Renames `from` onto `to`. On failure removes `from` (a folder with all it holds) and returns
// the rename's reason; "" on success.
std::string RenameOrRemove(const std::string& from, const std::string& to, bool folder) {
  std::error_code ec;
  std::filesystem::rename(from, to, ec);
  if (!ec) return "";
  const std::string reason = ec.message();  // before the removal below resets ec
  if (folder) {
    std::filesystem::remove_all(from, ec);
  } else {
    std::filesystem::remove(from, ec);
  }
  return reason;
}

// Writes the pieces to a new file at `temp`; on failure removes it and throws naming `path`.
void WriteTemporary(const std::string& path, const std::string& temp,
                    const std::vector<std::string_view>& pieces, bool sync) {
  std::FILE* f = std::fopen(temp.c_str(), "wb");
  if (f == nullptr) {
    const int open_errno = errno;
    FailWrite(path, std::strerror(open_errno));
  }
  // errno is taken right after the call that failed: small files are only flushed at
  // fflush/fclose, so a full disk (ENOSPC) shows up there, not at fwrite.
  bool failed = false;
  int error = 0;
  auto fail = [&] {
    if (!failed) error = errno;  // the first failure's cause
    failed = true;
  };
  for (const std::string_view piece : pieces) {
    if (!failed && !piece.empty() &&
        std::fwrite(piece.data(), 1, piece.size(), f) != piece.size()) {
      fail();
    }
  }
  if (!failed && std::fflush(f) != 0) fail();
  if (!failed && sync && ::fsync(::fileno(f)) != 0) fail();
  if (std::fclose(f) != 0) fail();
  if (failed) {
    std::remove(temp.c_str());
    FailWrite(path, error != 0 ? std::strerror(error) : "short write");
  }
}

}  // namespace

std::string ReadFileText(const std::string& path) {
  return core::ReadInputFile(path, core::kMaxReadBackFileBytes);
}

void WriteBytesAtomic(const std::string& path, const std::vector<std::string_view>& pieces,
                      const AtomicWriteOptions& options) {
  internal::ScopedCpuTimer timer(&internal::Counters().write_ns);
  if (options.create_folders) CreateParentFolders(path);
  const std::string temp = TempPathFor(path);
  WriteTemporary(path, temp, pieces, options.sync);
  CommitFile(temp, path);
  for (const std::string_view piece : pieces) internal::Counters().bytes += piece.size();
}

void WriteFileAtomic(const std::string& path, const std::string& contents) {
  if (internal::WriteQueue* queue = internal::ThreadWriteQueue()) {
    queue->QueueText(path, contents);
    return;
  }
  WriteBytesAtomic(path, {contents});
}

void CommitFile(const std::string& temp_path, const std::string& final_path) {
  const std::string reason = RenameOrRemove(temp_path, final_path, /*folder=*/false);
  if (!reason.empty()) FailWrite(final_path, reason);
}

std::string StagingPathFor(const std::string& final_path) {
  return final_path + ".partial" + UniqueNameSuffix();
}

void CommitFolder(const std::string& staging_path, const std::string& final_path) {
  const std::string reason = RenameOrRemove(staging_path, final_path, /*folder=*/true);
  if (!reason.empty()) {
    throw core::Error(core::Location{final_path, 0, 0}, "cannot create folder: " + reason);
  }
}

std::string TempPathFor(const std::string& final_path) {
  return final_path + ".tmp" + UniqueNameSuffix();
}

std::string UniqueNameSuffix() {
  // pid, a hash of the host name and a random part drawn once per process (so that hosts and
  // containers whose processes share a pid, e.g. pid 1 in every Kubernetes pod, still differ),
  // then a counter (so that threads of one process differ). Names only: no file's contents
  // depend on it.
  static const std::string prefix = [] {
    char host[256] = {};
    if (::gethostname(host, sizeof(host) - 1) != 0) host[0] = '\0';
    std::random_device device;
    const uint64_t random = (static_cast<uint64_t>(device()) << 32) ^ device();
    char buf[96];
    std::snprintf(buf, sizeof(buf), "%ld-%08x-%016llx-", static_cast<long>(::getpid()),
                  static_cast<unsigned>(std::hash<std::string>()(host) & 0xffffffffu),
                  static_cast<unsigned long long>(random));
    return std::string(buf);
  }();
  static std::atomic<uint64_t> counter{0};
  return prefix + std::to_string(counter.fetch_add(1));
}

namespace internal {

WriteQueue*& ThreadWriteQueue() {
  thread_local WriteQueue* queue = nullptr;
  return queue;
}

}  // namespace internal
}  // namespace tofir::io
