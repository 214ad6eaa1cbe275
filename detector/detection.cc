#include "detector/detection.h"

#include <algorithm>

namespace tofir::detector {

GroundDetection ToGround(const Detection& detection, const core::Transform& X_VR) {
  GroundDetection g;
  const core::Vec3 p_V = X_VR * detection.position_R;
  const core::Mat3 cov_V = X_VR.linear() * detection.covariance_R * X_VR.linear().transpose();
  g.position_m = p_V.head<2>();
  g.covariance_m2 = cov_V.topLeftCorner<2, 2>();
  g.score = detection.score;
  for (double t : detection.exposure_times_s) g.time_s = std::max(g.time_s, t);
  return g;
}

}  // namespace tofir::detector
