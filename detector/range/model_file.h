// What the range detector's model files share (segment_classifier.h, prism_classifier.h):
// versioned cv::FileStorage YAML (".gz" compressed) with a "format" and a "version" key, and
// Eigen vectors stored as 1 x n rows.
#pragma once

#include <string>

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace tofir::detector {

// Opened for writing with the header written; core::Error naming the file when it cannot be.
cv::FileStorage OpenModelForWriting(const std::string& path, const std::string& format,
                                    int version);
// Opened for reading with its format and version checked; core::Error naming the file and the
// key otherwise (`what`, e.g. "range model", in the foreign-file message).
cv::FileStorage OpenModelForReading(const std::string& path, const std::string& format, int version,
                                    const std::string& what);

cv::Mat ToRow(const Eigen::VectorXd& v);
// A 1 x n CV_64F row of finite values of key `key` (core::Error naming the file and key
// otherwise); ReadScaleRow also requires every value > 0 (a scaler's scale).
Eigen::VectorXd ReadRow(const cv::FileNode& node, const std::string& key, const std::string& path,
                        int n);
Eigen::VectorXd ReadScaleRow(const cv::FileNode& node, const std::string& key,
                             const std::string& path, int n);

}  // namespace tofir::detector
