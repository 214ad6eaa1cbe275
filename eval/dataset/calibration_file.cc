#include "eval/dataset/calibration_file.h"

#include <cmath>
#include <filesystem>
#include <utility>

#include <opencv2/core.hpp>

#include "core/error.h"
#include "eval/dataset/camera_info.h"
#include "eval/dataset/rig_transforms.h"
#include "io/png_io.h"

namespace tofir::eval {
namespace {

// Version of calibration.yaml's layout (its `version` key).
constexpr int kCalibrationVersion = 1;

void WriteSensor(cv::FileStorage& fs, const core::SensorCalibration& s) {
  const core::CameraIntrinsics& k = s.intrinsics;
  cv::Mat K = (cv::Mat_<double>(3, 3) << k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
  cv::Mat D(1, 5, CV_64F);
  for (int i = 0; i < 5; ++i) D.at<double>(0, i) = k.distortion[i];
  cv::Mat R(3, 3, CV_64F), t(3, 1, CV_64F);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) R.at<double>(r, c) = s.X_RS.linear()(r, c);
    t.at<double>(r, 0) = s.X_RS.translation()[r];
  }
  fs << "{";
  fs << "model" << s.model;
  fs << "image_width" << k.width << "image_height" << k.height;
  fs << "K" << K << "distortion" << D;
  fs << "R" << R << "t" << t;
  fs << "rate_hz" << s.rate_hz << "time_offset_s" << s.time_offset_s;
  fs << "}";
}

// Reads the keys of one calibration.yaml strictly; every error names the file and the key path.
class CalibrationReader {
 public:
  explicit CalibrationReader(std::string path) : path_(std::move(path)) {}

  [[noreturn]] void Fail(const std::string& key, const std::string& what) const {
    throw core::Error(core::Location{path_, 0, 0}, key + ": " + what);
  }

  cv::FileNode Child(const cv::FileNode& parent, const std::string& name,
                     const std::string& key) const {
    const cv::FileNode node = parent[name];
    if (node.isNone()) Fail(key, "missing");
    return node;
  }

  cv::FileNode Map(const cv::FileNode& parent, const std::string& name,
                   const std::string& key) const {
    const cv::FileNode node = Child(parent, name, key);
    if (!node.isMap()) Fail(key, "must be a map");
    return node;
  }

  double Number(const cv::FileNode& parent, const std::string& name, const std::string& key) const {
    const cv::FileNode node = Child(parent, name, key);
    if (!node.isReal() && !node.isInt()) Fail(key, "must be a number");
    return static_cast<double>(node);
  }

  int PositiveInt(const cv::FileNode& parent, const std::string& name,
                  const std::string& key) const {
    const cv::FileNode node = Child(parent, name, key);
    if (!node.isInt() || static_cast<int>(node) <= 0) Fail(key, "must be a positive integer");
    return static_cast<int>(node);
  }

  std::string String(const cv::FileNode& parent, const std::string& name,
                     const std::string& key) const {
    const cv::FileNode node = Child(parent, name, key);
    if (!node.isString()) Fail(key, "must be a string");
    return static_cast<std::string>(node);
  }

  // An opencv-matrix of rows x cols numbers, as doubles.
  cv::Mat Matrix(const cv::FileNode& parent, const std::string& name, const std::string& key,
                 int rows, int cols) const {
    const cv::FileNode node = Child(parent, name, key);
    cv::Mat m;
    try {
      node >> m;
    } catch (const cv::Exception&) {
      m.release();
    }
    if (m.empty() || m.rows != rows || m.cols != cols || m.channels() != 1) {
      Fail(key,
           "must be a " + std::to_string(rows) + "x" + std::to_string(cols) + " opencv-matrix");
    }
    m.convertTo(m, CV_64F);
    return m;
  }

  core::SensorCalibration Sensor(const cv::FileNode& node, const std::string& name,
                                 const std::string& key) const {
    core::SensorCalibration s;
    s.name = name;
    s.model = String(node, "model", key + ".model");
    core::CameraIntrinsics& k = s.intrinsics;
    k.width = PositiveInt(node, "image_width", key + ".image_width");
    k.height = PositiveInt(node, "image_height", key + ".image_height");
    ReadK(Matrix(node, "K", key + ".K", 3, 3), key + ".K", &k);
    const cv::Mat D = Matrix(node, "distortion", key + ".distortion", 1, 5);
    for (int i = 0; i < 5; ++i) k.distortion[i] = D.at<double>(0, i);
    s.X_RS =
        Pose(Matrix(node, "R", key + ".R", 3, 3), Matrix(node, "t", key + ".t", 3, 1), key + ".R");
    s.rate_hz = Number(node, "rate_hz", key + ".rate_hz");
    s.time_offset_s = Number(node, "time_offset_s", key + ".time_offset_s");
    return s;
  }

 private:
  void ReadK(const cv::Mat& K, const std::string& key, core::CameraIntrinsics* k) const {
    const bool pinhole = K.at<double>(0, 1) == 0 && K.at<double>(1, 0) == 0 &&
                         K.at<double>(2, 0) == 0 && K.at<double>(2, 1) == 0 &&
                         K.at<double>(2, 2) == 1;
    if (!pinhole) Fail(key, "must be a pinhole matrix [fx 0 cx; 0 fy cy; 0 0 1]");
    k->fx = K.at<double>(0, 0);
    k->fy = K.at<double>(1, 1);
    k->cx = K.at<double>(0, 2);
    k->cy = K.at<double>(1, 2);
    if (!(k->fx > 0 && k->fy > 0)) Fail(key, "focal lengths must be positive");
  }

  core::Transform Pose(const cv::Mat& R, const cv::Mat& t, const std::string& key_R) const {
    core::Transform X = core::Transform::Identity();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) X.linear()(r, c) = R.at<double>(r, c);
      X.translation()[r] = t.at<double>(r, 0);
    }
    // The file holds 16 significant digits, so a rotation written by tofir is orthonormal to
    // about 1e-15; 1e-9 still rejects a hand-edited matrix that is not a rotation.
    const core::Mat3 Rm = X.linear();
    if ((Rm.transpose() * Rm - core::Mat3::Identity()).norm() > 1e-9 ||
        std::abs(Rm.determinant() - 1) > 1e-9) {
      Fail(key_R, "must be a rotation matrix");
    }
    return X;
  }

  std::string path_;
};

}  // namespace

std::string CalibrationYaml(const core::RigCalibration& truth,
                            const core::RigCalibration& believed) {
  cv::FileStorage fs(
      ".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
  fs.writeComment(
      "tofir rig calibration. R, t: camera (OpenCV frame: x right, y down, z forward) in the rig "
      "frame, p_rig = R p_cam + t, metres. 'true' renders the frames; 'believed' is what the "
      "detector is given.");
  fs << "format"
     << "tofir-calibration"
     << "version" << kCalibrationVersion;
  fs << "sensors"
     << "[";
  for (const auto& s : truth.sensors) fs << s.name;
  fs << "]";
  for (const char* which : {"true", "believed"}) {
    const core::RigCalibration& rig = std::string(which) == "true" ? truth : believed;
    fs << which << "{";
    for (const auto& s : rig.sensors) {
      fs << s.name;
      WriteSensor(fs, s);
    }
    fs << "}";
  }
  return fs.releaseAndGetString();
}

void WriteCalibrationFile(const std::string& path, const core::RigCalibration& truth,
                          const core::RigCalibration& believed) {
  io::WriteFileAtomic(path, CalibrationYaml(truth, believed));
}

std::vector<std::string> WriteCalibrationFiles(const std::string& dir,
                                               const core::RigCalibration& truth,
                                               const core::RigCalibration& believed) {
  namespace fs = std::filesystem;
  std::vector<std::string> names = {"calibration.yaml", "rig.json"};
  WriteCalibrationFile((fs::path(dir) / names[0]).string(), truth, believed);
  io::WriteFileAtomic((fs::path(dir) / names[1]).string(),
                      RigTransformsJson(truth, believed).dump(2) + "\n");
  for (const core::SensorCalibration& s : truth.sensors) {
    names.push_back(CameraInfoFileName(s.name));
    io::WriteFileAtomic((fs::path(dir) / names.back()).string(), CameraInfoYaml(s));
  }
  return names;
}

core::RigCalibration ReadCalibrationFile(const std::string& path, const std::string& which) {
  if (which != "true" && which != "believed") {
    throw core::Error("calibration: which must be \"true\" or \"believed\", got \"" + which + "\"");
  }
  const CalibrationReader reader(path);
  cv::FileStorage fs;
  try {
    fs.open(path, cv::FileStorage::READ | cv::FileStorage::FORMAT_YAML);
  } catch (const cv::Exception& e) {
    throw core::Error(core::Location{path, 0, 0}, "malformed calibration YAML: " + e.msg);
  }
  if (!fs.isOpened()) throw core::Error(core::Location{path, 0, 0}, "cannot read the file");

  // The sensor names, then each sensor's entry in the chosen map.
  const cv::FileNode names = reader.Child(fs.root(), "sensors", "sensors");
  if (!names.isSeq() || names.empty()) reader.Fail("sensors", "must be a non-empty list");
  const cv::FileNode set = reader.Map(fs.root(), which, which);
  core::RigCalibration rig;
  for (const cv::FileNode& n : names) {
    if (!n.isString()) reader.Fail("sensors", "must list sensor names");
    const std::string name = static_cast<std::string>(n);
    const std::string key = which + "." + name;
    rig.sensors.push_back(reader.Sensor(reader.Map(set, name, key), name, key));
  }
  return rig;
}

}  // namespace tofir::eval
