// Writing images and files the way datasets need them: 16-bit and 8-bit PNG through OpenCV, each
// written to a temporary name in the same folder and renamed, so no reader ever sees half a file.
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

namespace tofir::io {

void WritePng16(const std::string& path, const core::ImageU16& image);
void WritePng8(const std::string& path, const core::ImageU8& image);  // 1 or 3 channels (RGB)
// The whole file as bytes; core::Error "cannot read file" naming the path when it cannot be read.
std::string ReadFileText(const std::string& path);
// Writes text atomically (temporary file + rename).
void WriteFileAtomic(const std::string& path, const std::string& contents);
// Renames a finished temporary file into place; throws core::Error naming the path on failure.
void CommitFile(const std::string& temp_path, const std::string& final_path);
// final_path + ".tmp" + UniqueNameSuffix().
std::string TempPathFor(const std::string& final_path);
// A suffix for temporary and staging names, unique across threads, processes and hosts sharing a
// folder: "<pid>-<host hash, 8 hex>-<random, 16 hex>-<counter>" (digits, a-f and '-' only).
std::string UniqueNameSuffix();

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

// CPU time this process has spent in PNG encoding, in hashing batched files and in writing files
// through this header, summed over threads, and the bytes written: how `tofir dataset` reports
// where its time goes.
struct WriteTimes {
  double encode_s = 0;
  double hash_s = 0;
  double write_s = 0;
  uint64_t bytes = 0;
};
WriteTimes CumulativeWriteTimes();

}  // namespace tofir::io
