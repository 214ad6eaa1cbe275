// Files and folders that appear whole or not at all: every write goes to a temporary name in the
// same folder and is renamed into place (rename is atomic within a file system), so no reader
// ever sees half a file, and a failed write leaves the old file (or none) and no temporary.
//
// The one writer, WriteBytesAtomic, does by default what the dataset, run and report files need
// and no more: the folder must exist, and the data is not synced to disk. fsync costs a disk
// round trip per file (a dataset frame writes dozens), and those outputs are checked against
// their manifests on resume, so a file lost in a power cut is found and written again. Callers
// that write a single file a user keeps (the glTF exporter) ask for `sync` (the bytes are on disk
// before the rename makes them visible) and `create_folders` (missing parent folders are
// made) through AtomicWriteOptions.
//
// Errors are core::Error naming the final path: "cannot write file: <reason>".
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace tofir::io {

// The whole file as bytes, read only when it is a regular file of at most
// core::kMaxReadBackFileBytes (core/input_file.h); core::Error naming the path otherwise (a folder,
// FIFO or device, too large, missing or unreadable).
std::string ReadFileText(const std::string& path);

struct AtomicWriteOptions {
  bool create_folders = false;  // create the missing parent folders of the path
  bool sync = false;            // fsync the temporary file before the rename
};

// Writes the pieces, one after the other, to TempPathFor(path) and renames that onto `path`.
// Never queued by an io::FileBatch. On failure the temporary file is removed.
void WriteBytesAtomic(const std::string& path, const std::vector<std::string_view>& pieces,
                      const AtomicWriteOptions& options = {});

// Writes text atomically. While an io::FileBatch (io/png_io.h) is open on this thread, the file
// is queued instead and written by FileBatch::Commit.
void WriteFileAtomic(const std::string& path, const std::string& contents);

// Renames a finished temporary file into place; throws core::Error naming the path on failure
// (after removing the temporary file).
void CommitFile(const std::string& temp_path, const std::string& final_path);

// A folder that appears whole or not at all: fill StagingPathFor(final) and CommitFolder it.
// final_path + ".partial" + UniqueNameSuffix(), a sibling of the final folder.
std::string StagingPathFor(const std::string& final_path);
// Renames a filled staging folder onto `final_path` (which must not exist or be empty); on
// failure removes the staging folder and throws core::Error naming final_path: "cannot create
// folder: <reason>".
void CommitFolder(const std::string& staging_path, const std::string& final_path);

// final_path + ".tmp" + UniqueNameSuffix().
std::string TempPathFor(const std::string& final_path);

// A suffix for temporary and staging names, unique across threads, processes and hosts sharing a
// folder: "<pid>-<host hash, 8 hex>-<random, 16 hex>-<counter>" (digits, a-f and '-' only).
std::string UniqueNameSuffix();

namespace internal {

// Where WriteFileAtomic hands its files while a batch is open on this thread (io::FileBatch).
class WriteQueue {
 public:
  virtual ~WriteQueue() = default;
  virtual void QueueText(const std::string& path, const std::string& contents) = 0;
};
// The queue open on this thread, or null; set by io::FileBatch only.
WriteQueue*& ThreadWriteQueue();

}  // namespace internal
}  // namespace tofir::io
