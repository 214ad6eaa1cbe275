#include "io/atomic_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "core/error.h"
#include "io/png_io.h"
#include "tests/test_util.h"

namespace tofir::io {
namespace {

namespace fs = std::filesystem;

// The names in a folder, so that a test can tell that no temporary file was left.
std::set<std::string> Names(const fs::path& dir) {
  std::set<std::string> names;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    names.insert(e.path().filename().string());
  }
  return names;
}

// The message of the core::Error that `write` throws ("" when it throws none).
template <typename F>
std::string ErrorOf(F write) {
  try {
    write();
  } catch (const core::Error& e) {
    return e.what();
  }
  return "";
}

TEST(AtomicFile, WriteAppearsWholeAndReplacesTheOldFile) {
  const fs::path dir = testing::TempDir("atomic_file_whole");
  const std::string path = (dir / "a.txt").string();
  WriteFileAtomic(path, "old contents");
  const std::string text(100000, 'x');
  WriteFileAtomic(path, text);
  EXPECT_EQ(ReadFileText(path), text);
  EXPECT_EQ(Names(dir), std::set<std::string>{"a.txt"});
}

TEST(AtomicFile, PiecesAreWrittenInOrder) {
  const fs::path dir = testing::TempDir("atomic_file_pieces");
  const std::string path = (dir / "b.bin").string();
  const std::string binary("\0\1\2", 3);
  WriteBytesAtomic(path, {"head", "", binary, "tail"});
  EXPECT_EQ(ReadFileText(path), "head" + binary + "tail");
  // Synced writes give the same bytes.
  AtomicWriteOptions sync;
  sync.sync = true;
  WriteBytesAtomic(path, {"synced"}, sync);
  EXPECT_EQ(ReadFileText(path), "synced");
}

TEST(AtomicFile, MissingFolderIsAnErrorUnlessAskedToCreateIt) {
  const fs::path dir = testing::TempDir("atomic_file_folders");
  const std::string path = (dir / "x" / "y" / "c.txt").string();
  const std::string error = ErrorOf([&] { WriteFileAtomic(path, "c"); });
  EXPECT_NE(error.find(path), std::string::npos) << error;
  EXPECT_NE(error.find("cannot write file"), std::string::npos) << error;
  EXPECT_FALSE(fs::exists(dir / "x"));

  AtomicWriteOptions create;
  create.create_folders = true;
  WriteBytesAtomic(path, {"c"}, create);
  EXPECT_EQ(ReadFileText(path), "c");
  EXPECT_EQ(Names(dir / "x" / "y"), std::set<std::string>{"c.txt"});
}

TEST(AtomicFile, FailedRenameLeavesNoTemporaryAndNamesThePath) {
  // The target is a folder that is not empty: the temporary file is written, the rename fails.
  const fs::path dir = testing::TempDir("atomic_file_rename");
  const fs::path target = dir / "d.txt";
  fs::create_directories(target / "inside");
  const std::string error = ErrorOf([&] { WriteFileAtomic(target.string(), "d"); });
  EXPECT_NE(error.find(target.string()), std::string::npos) << error;
  EXPECT_NE(error.find("cannot write file"), std::string::npos) << error;
  EXPECT_EQ(error.find("Success"), std::string::npos) << error;  // the rename's own reason
  EXPECT_EQ(Names(dir), std::set<std::string>{"d.txt"});
  EXPECT_TRUE(fs::is_directory(target / "inside"));
}

TEST(AtomicFile, FailedWriteToReadOnlyFolderLeavesNoTemporary) {
  const fs::path dir = testing::TempDir("atomic_file_read_only");
  WriteFileAtomic((dir / "e.txt").string(), "old");
  fs::permissions(dir, fs::perms::owner_read | fs::perms::owner_exec);
  if (::access(dir.c_str(), W_OK) == 0) {
    fs::permissions(dir, fs::perms::owner_all);
    GTEST_SKIP() << "this user can write into read-only folders (root)";
  }
  const std::string path = (dir / "e.txt").string();
  const std::string error = ErrorOf([&] { WriteFileAtomic(path, "new"); });
  fs::permissions(dir, fs::perms::owner_all);
  EXPECT_NE(error.find(path), std::string::npos) << error;
  EXPECT_EQ(ReadFileText(path), "old");
  EXPECT_EQ(Names(dir), std::set<std::string>{"e.txt"});
}

TEST(AtomicFile, ReadingAMissingFileNamesIt) {
  const fs::path dir = testing::TempDir("atomic_file_read");
  const std::string path = (dir / "missing.txt").string();
  const std::string error = ErrorOf([&] { ReadFileText(path); });
  EXPECT_NE(error.find(path), std::string::npos) << error;
  EXPECT_NE(error.find("cannot open file"), std::string::npos) << error;
}

// Issue 20: a manifest or record that is a folder, FIFO or device is refused before it is read
// (a folder read through std::ifstream threw std::ios_base::failure, "internal error").
TEST(AtomicFile, ReadingAFolderOrFifoIsAnErrorNamingIt) {
  const fs::path dir = testing::TempDir("atomic_file_read_special");
  const fs::path folder = dir / "manifest.json";
  fs::create_directories(folder);
  std::string error = ErrorOf([&] { ReadFileText(folder.string()); });
  EXPECT_EQ(error, folder.string() + ": is a folder, not a file");
  const fs::path fifo = dir / "record.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  error = ErrorOf([&] { ReadFileText(fifo.string()); });
  EXPECT_NE(error.find("is not a regular file"), std::string::npos) << error;
  error = ErrorOf([&] { ReadFileText("/dev/zero"); });
  EXPECT_NE(error.find("/dev/zero: is not a regular file"), std::string::npos) << error;
}

TEST(AtomicFile, OpenBatchQueuesTextUntilCommit) {
  const fs::path dir = testing::TempDir("atomic_file_batch");
  const std::string path = (dir / "f.txt").string();
  {
    FileBatch batch;
    WriteFileAtomic(path, "queued");
    EXPECT_FALSE(fs::exists(path));
    const std::vector<WrittenFile> written = batch.Commit(1);
    ASSERT_EQ(written.size(), 1u);
    EXPECT_EQ(written[0].bytes, 6u);
  }
  EXPECT_EQ(ReadFileText(path), "queued");
  // With the batch closed, writes happen at once again.
  WriteFileAtomic(path, "direct");
  EXPECT_EQ(ReadFileText(path), "direct");
}

TEST(AtomicFolder, StagingFolderIsRenamedIntoPlace) {
  const fs::path dir = testing::TempDir("atomic_folder_commit");
  const std::string target = (dir / "frame").string();
  const std::string staging = StagingPathFor(target);
  EXPECT_EQ(staging.rfind(target + ".partial", 0), 0u) << staging;
  fs::create_directories(staging);
  WriteFileAtomic((fs::path(staging) / "g.txt").string(), "g");
  CommitFolder(staging, target);
  EXPECT_EQ(ReadFileText((fs::path(target) / "g.txt").string()), "g");
  EXPECT_EQ(Names(dir), std::set<std::string>{"frame"});
}

TEST(AtomicFolder, FailedCommitRemovesTheStagingFolderAndNamesTheTarget) {
  const fs::path dir = testing::TempDir("atomic_folder_fail");
  const fs::path target = dir / "frame";
  fs::create_directories(target / "kept");  // a non-empty folder cannot be replaced by rename
  const std::string staging = StagingPathFor(target.string());
  fs::create_directories(staging);
  WriteFileAtomic((fs::path(staging) / "h.txt").string(), "h");
  const std::string error = ErrorOf([&] { CommitFolder(staging, target.string()); });
  EXPECT_NE(error.find(target.string()), std::string::npos) << error;
  EXPECT_NE(error.find("cannot create folder"), std::string::npos) << error;
  EXPECT_EQ(Names(dir), std::set<std::string>{"frame"});
  EXPECT_TRUE(fs::is_directory(target / "kept"));
}

TEST(AtomicFile, UniqueNameSuffixesDifferAndUseSafeCharacters) {
  std::set<std::string> seen;
  for (int i = 0; i < 100; ++i) {
    const std::string s = UniqueNameSuffix();
    EXPECT_EQ(s.find_first_not_of("0123456789abcdef-"), std::string::npos) << s;
    seen.insert(s);
  }
  EXPECT_EQ(seen.size(), 100u);
}

}  // namespace
}  // namespace tofir::io
