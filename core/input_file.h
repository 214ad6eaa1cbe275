// Reading a user's input file (a scenario, dataset spec, sensor preset or material library):
// only a regular file within a size limit is read, so a FIFO, a device such as /dev/zero or a
// folder is refused before anything blocks or grows without bound.
#pragma once

#include <cstdint>
#include <string>

namespace tofir::core {

// The largest input file read (16 MiB; the largest shipped scenario is a few kB).
inline constexpr uint64_t kMaxInputFileBytes = uint64_t{16} << 20;

// The bytes of `path`. core::Error naming the file when the path is empty, missing, not a
// regular file, larger than kMaxInputFileBytes, or unreadable.
std::string ReadInputFile(const std::string& path);

}  // namespace tofir::core
