// PNG and atomic file writes read back by an independent reader (OpenCV's imread), batches
// against unbatched writes for 1 and 2 threads, and failed writes: the error names the path and
// no temporary file is left behind.
#include "io/png_io.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "core/error.h"
#include "io/sha256.h"
#include "tests/test_util.h"

namespace tofir::io {
namespace {

namespace fs = std::filesystem;

// Images whose values cover the type's whole range, with no two neighbours alike.
core::ImageU16 Image16() {
  core::ImageU16 image(37, 23);
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x)
      image.at(x, y) = static_cast<uint16_t>(x * 1777 + y * 2857);
  }
  image.at(0, 0) = 0;
  image.at(1, 0) = 65535;
  return image;
}

core::ImageU8 Image8(int channels) {
  core::ImageU8 image(29, 17, channels);
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < image.width(); ++x) {
      for (int c = 0; c < channels; ++c)
        image.at(x, y, c) = static_cast<uint8_t>(x * 9 + y * 31 + c * 85);
    }
  }
  image.at(0, 0, 0) = 0;
  image.at(1, 0, 0) = 255;
  return image;
}

// The names of the files in a folder.
std::vector<std::string> Listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    names.push_back(e.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

TEST(PngIo, SixteenBitPngReadsBackEqual) {
  const std::string path = (testing::TempDir("png_io_16") / "a.png").string();
  const core::ImageU16 image = Image16();
  WritePng16(path, image);
  const cv::Mat m = cv::imread(path, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(m.type(), CV_16UC1);
  ASSERT_EQ(m.cols, image.width());
  ASSERT_EQ(m.rows, image.height());
  for (int y = 0; y < m.rows; ++y) {
    for (int x = 0; x < m.cols; ++x)
      ASSERT_EQ(m.at<uint16_t>(y, x), image.at(x, y)) << x << "," << y;
  }
}

TEST(PngIo, EightBitGreyAndRgbPngsReadBackEqual) {
  const fs::path dir = testing::TempDir("png_io_8");
  const core::ImageU8 grey = Image8(1), rgb = Image8(3);
  WritePng8((dir / "grey.png").string(), grey);
  WritePng8((dir / "rgb.png").string(), rgb);
  const cv::Mat g = cv::imread((dir / "grey.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(g.type(), CV_8UC1);
  const cv::Mat c = cv::imread((dir / "rgb.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(c.type(), CV_8UC3);
  ASSERT_EQ(c.cols, rgb.width());
  ASSERT_EQ(c.rows, rgb.height());
  for (int y = 0; y < g.rows; ++y) {
    for (int x = 0; x < g.cols; ++x) {
      ASSERT_EQ(g.at<uint8_t>(y, x), grey.at(x, y));
      // The image is RGB; OpenCV returns BGR.
      const cv::Vec3b bgr = c.at<cv::Vec3b>(y, x);
      ASSERT_EQ(bgr[2], rgb.at(x, y, 0));
      ASSERT_EQ(bgr[1], rgb.at(x, y, 1));
      ASSERT_EQ(bgr[0], rgb.at(x, y, 2));
    }
  }
}

// One frame's files: two PNGs of each kind and a text file, written into `dir`.
void WriteFrame(const fs::path& dir) {
  WritePng16((dir / "depth.png").string(), Image16());
  WritePng8((dir / "grey.png").string(), Image8(1));
  WriteFileAtomic((dir / "labels.json").string(), "{\"people\": []}\n");
  WritePng8((dir / "rgb.png").string(), Image8(3));
}

TEST(FileBatch, SameBytesAndDigestsAsUnbatchedWritesForOneAndTwoThreads) {
  const fs::path plain = testing::TempDir("file_batch_plain");
  WriteFrame(plain);
  const std::vector<std::string> names = Listing(plain);
  ASSERT_EQ(names.size(), 4u);
  for (int threads : {1, 2}) {
    SCOPED_TRACE(threads);
    const fs::path dir = testing::TempDir("file_batch_" + std::to_string(threads));
    std::vector<WrittenFile> written;
    {
      FileBatch batch;
      WriteFrame(dir);
      EXPECT_TRUE(Listing(dir).empty()) << "a batch only queues until Commit";
      written = batch.Commit(threads);
    }
    EXPECT_EQ(Listing(dir), names);  // no temporary files left
    // Returned in queue order (WriteFrame's), each with the digest and size of its bytes.
    const std::vector<std::string> order = {"depth.png", "grey.png", "labels.json", "rgb.png"};
    ASSERT_EQ(written.size(), order.size());
    for (std::size_t i = 0; i < order.size(); ++i) {
      const std::string expected = ReadFileText((plain / order[i]).string());
      EXPECT_EQ(written[i].path, (dir / order[i]).string());
      EXPECT_EQ(ReadFileText(written[i].path), expected) << order[i];
      EXPECT_EQ(written[i].sha256, Sha256Hex(expected));
      EXPECT_EQ(written[i].bytes, expected.size());
    }
  }
}

TEST(FileBatch, ClosedWithoutCommitWritesNothing) {
  const fs::path dir = testing::TempDir("file_batch_dropped");
  {
    FileBatch batch;
    WriteFrame(dir);
  }
  EXPECT_TRUE(Listing(dir).empty());
  WriteFileAtomic((dir / "after.txt").string(), "x");  // the batch is closed: written at once
  EXPECT_EQ(Listing(dir), std::vector<std::string>{"after.txt"});
}

// A write's core::Error names the file it was writing.
template <typename Write>
void ExpectWriteErrorNaming(const std::string& path, Write write) {
  try {
    write();
    FAIL() << "no error writing " << path;
  } catch (const core::Error& e) {
    EXPECT_EQ(e.where().file, path);
    EXPECT_NE(e.message().find("cannot write file"), std::string::npos) << e.what();
  }
}

TEST(PngIo, WriteIntoMissingFolderNamesThePath) {
  const fs::path dir = testing::TempDir("png_io_missing");
  const std::string path = (dir / "absent" / "a.png").string();
  ExpectWriteErrorNaming(path, [&] { WritePng16(path, Image16()); });
  ExpectWriteErrorNaming(path, [&] { WriteFileAtomic(path, "text"); });
  EXPECT_TRUE(Listing(dir).empty());
  // In a batch, the failed file's error comes after the good files are written.
  {
    FileBatch batch;
    WritePng8((dir / "good.png").string(), Image8(1));
    WritePng16(path, Image16());
    ExpectWriteErrorNaming(path, [&] { batch.Commit(2); });
  }
  EXPECT_EQ(Listing(dir), std::vector<std::string>{"good.png"});
}

TEST(PngIo, WriteIntoReadOnlyFolderNamesThePathAndLeavesNoTemporaryFile) {
  const fs::path dir = testing::TempDir("png_io_readonly");
  ASSERT_EQ(::chmod(dir.c_str(), 0555), 0);
  if (::access(dir.c_str(), W_OK) == 0) {
    ::chmod(dir.c_str(), 0755);
    GTEST_SKIP() << "running with privileges that ignore folder permissions";
  }
  const std::string path = (dir / "a.png").string();
  ExpectWriteErrorNaming(path, [&] { WritePng8(path, Image8(3)); });
  ExpectWriteErrorNaming(path, [&] { WriteFileAtomic(path, "text"); });
  EXPECT_TRUE(Listing(dir).empty());
  ::chmod(dir.c_str(), 0755);
}

// A failed rename (the final name is a folder) removes the temporary file it was renaming.
TEST(PngIo, FailedCommitRemovesTheTemporaryFile) {
  const fs::path dir = testing::TempDir("png_io_commit");
  fs::create_directories(dir / "taken" / "inside");
  const std::string path = (dir / "taken").string();
  ExpectWriteErrorNaming(path, [&] { WritePng16(path, Image16()); });
  EXPECT_EQ(Listing(dir), std::vector<std::string>{"taken"});
}

}  // namespace
}  // namespace tofir::io
