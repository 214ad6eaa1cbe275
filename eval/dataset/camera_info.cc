#include "eval/dataset/camera_info.h"

#include <sstream>
#include <vector>

#include "eval/sweep/csv_table.h"  // ShortestNumber

namespace tofir::eval {
namespace {

// A camera_calibration_parsers matrix: rows, cols and the row-major data as a flow sequence, each
// number in its shortest exact form (so K survives bit for bit).
void WriteMatrix(std::ostringstream& out, const char* key, int rows, int cols,
                 const std::vector<double>& data) {
  out << key << ":\n  rows: " << rows << "\n  cols: " << cols << "\n  data: [";
  for (std::size_t i = 0; i < data.size(); ++i) out << (i ? ", " : "") << ShortestNumber(data[i]);
  out << "]\n";
}

}  // namespace

std::string CameraInfoFileName(const std::string& sensor) { return sensor + "_camera_info.yaml"; }

std::string CameraInfoYaml(const core::SensorCalibration& sensor) {
  const core::CameraIntrinsics& k = sensor.intrinsics;
  std::ostringstream out;
  out << "# tofir " << sensor.name << " (" << sensor.model
      << "): ROS camera_info, the true calibration the images were rendered with\n";
  out << "image_width: " << k.width << "\nimage_height: " << k.height << "\n";
  out << "camera_name: " << sensor.name << "\n";
  WriteMatrix(out, "camera_matrix", 3, 3, {k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1});
  out << "distortion_model: plumb_bob\n";
  WriteMatrix(out, "distortion_coefficients", 1, 5,
              std::vector<double>(k.distortion.begin(), k.distortion.end()));
  WriteMatrix(out, "rectification_matrix", 3, 3, {1, 0, 0, 0, 1, 0, 0, 0, 1});
  WriteMatrix(out, "projection_matrix", 3, 4, {k.fx, 0, k.cx, 0, 0, k.fy, k.cy, 0, 0, 0, 1, 0});
  return out.str();
}

}  // namespace tofir::eval
