#include "eval/dataset/calibration_file.h"

#include <opencv2/core.hpp>

#include "io/png_io.h"

namespace tofir::eval {
namespace {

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

}  // namespace

std::string CalibrationYaml(const core::RigCalibration& truth,
                            const core::RigCalibration& believed) {
  cv::FileStorage fs(
      ".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
  fs.writeComment(
      "tofir rig calibration. R, t: camera (OpenCV frame: x right, y down, z forward) in the rig "
      "frame, p_rig = R p_cam + t, metres. 'true' renders the frames; 'believed' is what the "
      "detector is given.");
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

}  // namespace tofir::eval
