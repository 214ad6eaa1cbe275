// The checked PNG reader (io/png_read.h) on files OpenCV writes and on damaged ones: the header
// is read as libpng wrote it, a PNG of another kind or a larger one is refused before decoding
// (its data may be absent), a truncated one after; every error names the file.
#include "io/png_read.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "core/error.h"
#include "tests/test_util.h"

namespace tofir::io {
namespace {

namespace fs = std::filesystem;

std::string Write(const fs::path& dir, const std::string& name, const cv::Mat& m) {
  const std::string path = (dir / name).string();
  EXPECT_TRUE(cv::imwrite(path, m));
  return path;
}

// The error message of f(), "" when it throws none.
template <class F>
std::string ErrorOf(const F& f) {
  try {
    f();
  } catch (const core::Error& e) {
    return e.what();
  }
  return "";
}

TEST(PngRead, HeadersAreThoseOpenCvWrote) {
  const fs::path dir = testing::TempDir("png_read_headers");
  const PngHeader grey16 = ReadPngHeader(Write(dir, "a.png", cv::Mat(23, 37, CV_16UC1, 7)));
  EXPECT_EQ(grey16.width, 37);
  EXPECT_EQ(grey16.height, 23);
  EXPECT_EQ(grey16.bit_depth, 16);
  EXPECT_EQ(grey16.color_type, 0);
  const PngHeader rgba = ReadPngHeader(Write(dir, "b.png", cv::Mat(5, 6, CV_8UC4)));
  EXPECT_EQ(rgba.bit_depth, 8);
  EXPECT_EQ(rgba.color_type, 6);
  const cv::Mat m = ReadGreyPng(Write(dir, "c.png", cv::Mat(23, 37, CV_16UC1, 7)), 16);
  EXPECT_EQ(m.type(), CV_16UC1);
  EXPECT_EQ(m.at<uint16_t>(22, 36), 7);
}

TEST(PngRead, WrongKindsAndBombsAreRefusedBeforeDecoding) {
  const fs::path dir = testing::TempDir("png_read_refused");
  const std::string eight = Write(dir, "eight.png", cv::Mat(4, 4, CV_8UC1, 1));
  EXPECT_NE(ErrorOf([&] { ReadGreyPng(eight, 16); }).find("eight.png"), std::string::npos);
  EXPECT_NE(
      ErrorOf([&] { ReadGreyPng(eight, 16); }).find("expected a 16-bit grey PNG, found 8-bit grey"),
      std::string::npos);
  const std::string rgba = Write(dir, "rgba.png", cv::Mat(4, 4, CV_8UC4));
  EXPECT_NE(ErrorOf([&] { ReadGreyPng(rgba, 8); }).find("found 8-bit RGBA"), std::string::npos);
  // A header claiming 100000 x 100000 pixels, without any image data behind it.
  const unsigned char bomb[] = {0x89, 'P', 'N',  'G',  '\r', '\n', 0x1a, '\n', 0,    0,
                                0,    13,  'I',  'H',  'D',  'R',  0,    1,    0x86, 0xa0,
                                0,    1,   0x86, 0xa0, 16,   0,    0,    0,    0};
  const std::string bomb_path = (dir / "bomb.png").string();
  std::ofstream(bomb_path, std::ios::binary)
      .write(reinterpret_cast<const char*>(bomb), sizeof(bomb));
  EXPECT_NE(ErrorOf([&] { ReadGreyPng(bomb_path, 16); }).find("100000 x 100000 pixels"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { ReadGreyPng((dir / "missing.png").string(), 16); }).find("missing"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { ReadGreyPng(dir.string(), 16); }).find("not a regular file"),
            std::string::npos);
  std::ofstream((dir / "text.png").string()) << "not an image";
  EXPECT_NE(ErrorOf([&] { ReadGreyPng((dir / "text.png").string(), 16); }).find("not a PNG"),
            std::string::npos);
}

TEST(PngRead, ATruncatedFileIsAnErrorNamingIt) {
  const fs::path dir = testing::TempDir("png_read_truncated");
  cv::Mat noise(64, 64, CV_16UC1);
  cv::randu(noise, 0, 65535);
  const std::string path = Write(dir, "cut.png", noise);
  const auto size = fs::file_size(path);
  fs::resize_file(path, size / 2);
  const std::string error = ErrorOf([&] { ReadGreyPng(path, 16); });
  EXPECT_NE(error.find("cut.png"), std::string::npos) << error;
  EXPECT_NE(error.find("cannot decode"), std::string::npos) << error;
}

}  // namespace
}  // namespace tofir::io
