// Writing images the way datasets need them: 16-bit and 8-bit PNG through OpenCV, each written
// atomically (io/atomic_file.h), and the FileBatch that encodes and writes a frame's files
// together.
//
// PNG settings: OpenCV's fast path (every row filtered with PNG's Sub filter, zlib level 1,
// default strategy). A default-rig dataset frame takes half the CPU time of level 3 with libpng's
// adaptive filters, for 10 % more PNG bytes (docs/dataset.md "Throughput").
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/image.h"
#include "io/atomic_file.h"  // FileBatch queues WriteFileAtomic's files too

namespace tofir::io {

void WritePng16(const std::string& path, const core::ImageU16& image);
void WritePng8(const std::string& path, const core::ImageU8& image);  // 1 or 3 channels (RGB)

// A file written by FileBatch::Commit: its path as given, SHA-256 (lower-case hex) and size.
struct WrittenFile {
  std::string path;
  std::string sha256;
  uint64_t bytes = 0;
};

// The files of one frame, encoded and written together. While a batch is open on a thread,
// WritePng16, WritePng8 and WriteFileAtomic called on that thread only queue their file (the
// image or text is copied); Commit then encodes the PNGs on up to `threads` threads (largest
// first), hashes each file's bytes in memory and writes it atomically. The bytes are those of an
// unbatched write, whatever the thread count. On a failed write Commit throws the core::Error of
// the first failed file in queue order, after every other file has been attempted. Batches do
// not nest; a batch closed without Commit writes nothing.
class FileBatch {
 public:
  FileBatch();
  ~FileBatch();
  FileBatch(const FileBatch&) = delete;
  FileBatch& operator=(const FileBatch&) = delete;

  // Writes the queued files; returns them in queue order. The batch is empty (and open) after.
  std::vector<WrittenFile> Commit(int threads);

  struct Queue;  // the queued files (png_io.cc)

 private:
  std::unique_ptr<Queue> queue_;
};

}  // namespace tofir::io
