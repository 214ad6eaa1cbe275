#include "io/png_read.h"

#include <algorithm>
#include <array>
#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>

#include "core/error.h"

namespace tofir::io {

namespace {

[[noreturn]] void Refuse(const std::string& path, const std::string& why) {
  throw core::Error(core::Location{path, 0, 0}, why);
}

}  // namespace

PngHeader ReadPngHeader(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) Refuse(path, "file missing");
  if (!std::filesystem::is_regular_file(path, ec)) Refuse(path, "not a regular file");
  // The 8-byte signature, then the IHDR chunk: length 13, type, width and height (big-endian),
  // bit depth and colour type.
  std::array<unsigned char, 26> b{};
  std::ifstream in(path, std::ios::binary);
  in.read(reinterpret_cast<char*>(b.data()), static_cast<std::streamsize>(b.size()));
  static constexpr std::array<unsigned char, 16> kStart = {
      0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0, 0, 0, 13, 'I', 'H', 'D', 'R'};
  if (!in || !std::equal(kStart.begin(), kStart.end(), b.begin())) {
    Refuse(path, "not a PNG file");
  }
  const auto be32 = [&](int at) {
    return (static_cast<int64_t>(b[at]) << 24) | (static_cast<int64_t>(b[at + 1]) << 16) |
           (static_cast<int64_t>(b[at + 2]) << 8) | static_cast<int64_t>(b[at + 3]);
  };
  PngHeader h;
  h.width = be32(16);
  h.height = be32(20);
  h.bit_depth = b[24];
  h.color_type = b[25];
  if (h.width <= 0 || h.height <= 0) Refuse(path, "a PNG with a zero size");
  return h;
}

cv::Mat ReadGreyPng(const std::string& path, int bits, int64_t max_pixels) {
  const PngHeader h = ReadPngHeader(path);
  if (h.color_type != 0 || h.bit_depth != bits) {
    static const char* kColour[] = {"grey", "?", "RGB", "palette", "grey + alpha", "?", "RGBA"};
    const std::string colour = h.color_type <= 6 ? kColour[h.color_type] : "?";
    Refuse(path, "expected a " + std::to_string(bits) + "-bit grey PNG, found " +
                     std::to_string(h.bit_depth) + "-bit " + colour);
  }
  if (h.width > max_pixels / h.height) {
    Refuse(path, std::to_string(h.width) + " x " + std::to_string(h.height) +
                     " pixels, more than the " + std::to_string(max_pixels) + " allowed");
  }
  cv::Mat m = cv::imread(path, cv::IMREAD_UNCHANGED);
  if (m.empty() || m.channels() != 1 || m.depth() != (bits == 16 ? CV_16U : CV_8U) ||
      m.cols != h.width || m.rows != h.height) {
    Refuse(path, "cannot decode the PNG (truncated or damaged)");
  }
  return m;
}

}  // namespace tofir::io
