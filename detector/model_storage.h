// Reading a model file (tofir train and train-range write them: cv::FileStorage YAML, ".gz"
// compressed): the file is read and inflated into memory within limits before OpenCV parses it,
// so a folder, FIFO or device is refused unread and a decompression bomb (a small gzip that
// inflates to gigabytes) stops at the limit instead of filling memory.
#pragma once

#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

namespace tofir::detector {

// The most bytes a model file may hold once inflated: 64 MiB (the largest shipped model, the
// SVM, holds 1 MB). The file itself is an input file of at most 16 MiB (core/input_file.h).
inline constexpr uint64_t kMaxModelBytes = uint64_t{64} << 20;

// The model file at `path` opened for reading; core::Error naming it when it is not a regular
// file within the limits, not valid gzip, or not a file OpenCV can parse.
cv::FileStorage OpenModelStorage(const std::string& path);

}  // namespace tofir::detector
