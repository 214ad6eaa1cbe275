// What every person-detection pipeline gives the rest of the loop (docs/closed_loop.md): a 3D
// position in the rig frame with its covariance, a score, the sensors it came from and the
// exposure times of their frames. The thermal + depth fusion, the depth-only clusters and the
// range + IR detector all produce it; the tracker (detector/tracking/) consumes only this.
//
// The rig frame is the body frame of the sensor rig: x forward, y left, z up, in metres. A
// pipeline sees sensor frames and the believed calibration only (core/calibration.h).
#pragma once

#include <string>
#include <vector>

#include "core/math.h"

namespace tofir::detector {

// An image box of one source sensor, for reports and previews (pixels of that sensor).
struct ImageBox {
  std::string sensor;
  int x = 0, y = 0, width = 0, height = 0;
};

struct Detection {
  core::Vec3 position_R = core::Vec3::Zero();    // m, rig frame: the person's visible centre
  core::Mat3 covariance_R = core::Mat3::Zero();  // m², of position_R
  double score = 0;                              // [0, 1]: the pipeline's confidence
  std::vector<std::string> sources;              // sensor names, e.g. {"thermal", "tof"}
  std::vector<double> exposure_times_s;          // the frame time of each source, s
  std::vector<ImageBox> boxes;                   // where it was seen, per source with an image
};

// The ground-plane position of a detection in the vehicle frame (x forward, y left, z up, origin
// on the floor) given the rig's mounting X_VR, and its 2x2 covariance.
struct GroundDetection {
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  Eigen::Matrix2d covariance_m2 = Eigen::Matrix2d::Zero();
  double score = 0;
  double time_s = 0;  // the latest exposure time of its sources
};
GroundDetection ToGround(const Detection& detection, const core::Transform& X_VR);

}  // namespace tofir::detector
