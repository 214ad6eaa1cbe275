// Reading a user's input file (a scenario, dataset spec, sensor preset or material library):
// only a regular file within a size limit is read, so a FIFO, a device such as /dev/zero or a
// folder is refused before anything blocks or grows without bound.
#pragma once

#include <cstdint>
#include <string>

namespace tofir::core {

// The largest input file read (16 MiB; the largest shipped scenario is a few kB).
inline constexpr uint64_t kMaxInputFileBytes = uint64_t{16} << 20;

// The largest file tofir wrote that it reads back (dataset manifests, frame records and labels,
// sweep results): 1 GiB, a manifest of about 400,000 frames.
inline constexpr uint64_t kMaxReadBackFileBytes = uint64_t{1} << 30;

// The bytes of `path`. core::Error naming the file when the path is empty, missing, not a
// regular file, larger than `max_bytes`, or unreadable.
std::string ReadInputFile(const std::string& path, uint64_t max_bytes = kMaxInputFileBytes);

}  // namespace tofir::core
