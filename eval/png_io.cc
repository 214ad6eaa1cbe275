#include "eval/png_io.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "core/error.h"

namespace tofir::eval {
namespace {

void EncodePng(const std::string& path, const cv::Mat& mat) {
  std::vector<uchar> bytes;
  // Compression 3: a good size/speed balance for depth images.
  if (!cv::imencode(".png", mat, bytes, {cv::IMWRITE_PNG_COMPRESSION, 3})) {
    throw core::Error(core::Location{path, 0, 0}, "PNG encoding failed");
  }
  WriteFileAtomic(path, std::string(bytes.begin(), bytes.end()));
}

}  // namespace

std::string TempPathFor(const std::string& final_path) {
  return final_path + ".tmp" + std::to_string(::getpid());
}

void CommitFile(const std::string& temp_path, const std::string& final_path) {
  std::error_code ec;
  std::filesystem::rename(temp_path, final_path, ec);
  if (ec) {
    std::filesystem::remove(temp_path, ec);
    throw core::Error(core::Location{final_path, 0, 0}, "cannot write file: " + ec.message());
  }
}

void WriteFileAtomic(const std::string& path, const std::string& contents) {
  const std::string temp = TempPathFor(path);
  {
    std::FILE* f = std::fopen(temp.c_str(), "wb");
    if (f == nullptr) {
      throw core::Error(core::Location{path, 0, 0},
                        std::string("cannot write file: ") + std::strerror(errno));
    }
    const bool ok = std::fwrite(contents.data(), 1, contents.size(), f) == contents.size();
    const int saved_errno = errno;
    const bool closed = std::fclose(f) == 0;
    if (!ok || !closed) {
      std::remove(temp.c_str());
      throw core::Error(core::Location{path, 0, 0},
                        std::string("cannot write file: ") + std::strerror(saved_errno));
    }
  }
  CommitFile(temp, path);
}

void WritePng16(const std::string& path, const core::ImageU16& image) {
  TOFIR_CHECK(image.channels() == 1);
  const cv::Mat mat(image.height(), image.width(), CV_16UC1, const_cast<uint16_t*>(image.data()));
  EncodePng(path, mat);
}

void WritePng8(const std::string& path, const core::ImageU8& image) {
  TOFIR_CHECK(image.channels() == 1 || image.channels() == 3);
  cv::Mat mat(image.height(), image.width(), image.channels() == 1 ? CV_8UC1 : CV_8UC3,
              const_cast<uint8_t*>(image.data()));
  if (image.channels() == 3) {
    cv::Mat bgr;
    cv::cvtColor(mat, bgr, cv::COLOR_RGB2BGR);
    EncodePng(path, bgr);
  } else {
    EncodePng(path, mat);
  }
}

}  // namespace tofir::eval
