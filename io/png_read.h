// Reading the PNGs of a dataset folder, which a user may have replaced or damaged: the header
// (IHDR) is checked before anything is decoded, so a PNG of the wrong kind or a decompression
// bomb is refused with one line naming the file instead of being read past its end or decoded
// into gigabytes.
#pragma once

#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

namespace tofir::io {

// IHDR: size, bits per sample and PNG colour type (0 grey, 2 RGB, 3 palette, 4 grey + alpha,
// 6 RGBA).
struct PngHeader {
  int64_t width = 0, height = 0;
  int bit_depth = 0;
  int color_type = 0;
};

// core::Error naming the file when it is missing, not a regular file or not a PNG.
PngHeader ReadPngHeader(const std::string& path);

constexpr int64_t kMaxPngPixels = int64_t{1} << 26;  // 8192 x 8192

// A single-channel PNG (grey, no alpha, no palette) of `bits` (8 or 16) bits per pixel, decoded
// (CV_8UC1 or CV_16UC1). core::Error naming the file for another kind, more than `max_pixels`
// pixels, or data that does not decode to the size of its header.
cv::Mat ReadGreyPng(const std::string& path, int bits, int64_t max_pixels = kMaxPngPixels);

}  // namespace tofir::io
