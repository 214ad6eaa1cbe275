#include "detector/range/model_file.h"

#include "core/error.h"
#include "detector/model_storage.h"
#include "detector/thermal/thermal_classifier.h"

namespace tofir::detector {

cv::FileStorage OpenModelForWriting(const std::string& path, const std::string& format,
                                    int version) {
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::WRITE | cv::FileStorage::BASE64);
  } catch (const cv::Exception&) {
  }
  if (!fs.isOpened()) throw core::Error(path + ": cannot write model file");
  fs << "format" << format << "version" << version;
  return fs;
}

cv::FileStorage OpenModelForReading(const std::string& path, const std::string& format, int version,
                                    const std::string& what) {
  cv::FileStorage fs = OpenModelStorage(path);
  if (!fs["format"].isString() || fs["format"].string() != format) {
    throw core::Error(path + ": key 'format' must be '" + format + "' (not a " + what + ")");
  }
  if (static_cast<int>(ReadRealKey(fs.root(), "version", path)) != version) {
    throw core::Error(path + ": key 'version' must be " + std::to_string(version));
  }
  return fs;
}

cv::Mat ToRow(const Eigen::VectorXd& v) {
  cv::Mat m(1, static_cast<int>(v.size()), CV_64F);
  for (int i = 0; i < m.cols; ++i) m.at<double>(0, i) = v(i);
  return m;
}

Eigen::VectorXd ReadRow(const cv::FileNode& node, const std::string& key, const std::string& path,
                        int n) {
  const cv::Mat m = ReadMatKey(node, key, path, 1, n);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v(i) = m.at<double>(0, i);
  if (!v.allFinite()) throw core::Error(path + ": key '" + key + "' holds a non-finite value");
  return v;
}

Eigen::VectorXd ReadScaleRow(const cv::FileNode& node, const std::string& key,
                             const std::string& path, int n) {
  const Eigen::VectorXd v = ReadRow(node, key, path, n);
  if ((v.array() <= 0).any()) throw core::Error(path + ": key '" + key + "' must be > 0");
  return v;
}

}  // namespace tofir::detector
