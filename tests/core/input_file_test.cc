// Bad input files (issue 20, finding 5): a folder, a FIFO, a device and a file over the limit are
// refused in one line naming the file, before anything is read; an empty path is an error.
#include "core/input_file.h"

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/config_reader.h"
#include "core/error.h"
#include "tests/test_util.h"

namespace tofir::core {
namespace {

namespace fs = std::filesystem;

// What LoadFile throws for `path`; a test failure when it throws nothing.
std::string LoadError(const std::string& path) {
  try {
    ConfigNode::LoadFile(path);
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << path << " was read";
  return "";
}

TEST(InputFile, ReadsARegularFile) {
  const fs::path file = testing::TempDir("input_file_regular") / "a.yaml";
  std::ofstream(file) << "seed: 7\n";
  EXPECT_EQ(ReadInputFile(file.string()), "seed: 7\n");
  EXPECT_EQ(ConfigNode::LoadFile(file.string()).Get<int>("seed"), 7);
}

TEST(InputFile, RefusesFoldersFifosAndDevices) {
  const fs::path dir = testing::TempDir("input_file_special");
  EXPECT_EQ(LoadError(dir.string()), dir.string() + ": is a folder, not a file");
  const fs::path fifo = dir / "fifo.yaml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(LoadError(fifo.string()),
            fifo.string() + ": is not a regular file (a FIFO, device or socket is not read)");
  EXPECT_EQ(LoadError("/dev/zero"),
            "/dev/zero: is not a regular file (a FIFO, device or socket is not read)");
  EXPECT_EQ(LoadError((dir / "missing.yaml").string()),
            (dir / "missing.yaml").string() + ": cannot open file");
}

TEST(InputFile, RefusesFilesOverTheLimit) {
  const fs::path dir = testing::TempDir("input_file_size");
  const fs::path at_limit = dir / "at_limit.yaml";
  std::ofstream(at_limit) << "seed: 7\n";
  fs::resize_file(at_limit, kMaxInputFileBytes);  // the rest is NUL bytes: a YAML error, not size
  EXPECT_EQ(LoadError(at_limit.string()).find("more than the limit"), std::string::npos);
  const fs::path big = dir / "big.yaml";
  std::ofstream(big) << "seed: 7\n";
  fs::resize_file(big, kMaxInputFileBytes + 1);  // sparse: no disk used
  EXPECT_EQ(LoadError(big.string()),
            big.string() + ": is 16777217 bytes, more than the limit of 16777216 (16 MiB)");
}

// Files tofir reads back (manifests, records) have their own limit, 1 GiB.
TEST(InputFile, ReadBackFilesHaveTheirOwnLimit) {
  const fs::path dir = testing::TempDir("input_file_read_back");
  const fs::path manifest = dir / "manifest.json";
  std::ofstream(manifest) << "{}";
  fs::resize_file(manifest, kMaxInputFileBytes + 1);  // sparse: over the input limit only
  EXPECT_EQ(ReadInputFile(manifest.string(), kMaxReadBackFileBytes).size(), kMaxInputFileBytes + 1);
  fs::resize_file(manifest, kMaxReadBackFileBytes + 1);
  try {
    ReadInputFile(manifest.string(), kMaxReadBackFileBytes);
    ADD_FAILURE() << "no error over the read-back limit";
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()), manifest.string() +
                                         ": is 1073741825 bytes, more than the limit of "
                                         "1073741824 (1024 MiB)");
  }
  fs::remove(manifest);
}

TEST(InputFile, EmptyPathIsAnError) { EXPECT_EQ(LoadError(""), "an input file path is empty"); }

}  // namespace
}  // namespace tofir::core
