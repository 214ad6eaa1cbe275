#include "core/math.h"

#include <algorithm>
#include <cmath>

namespace tofir::core {

Mat3 RotationFromRpyDeg(const Vec3& rpy_deg) {
  const Vec3 r = rpy_deg * (kPi / 180.0);
  return (Eigen::AngleAxisd(r.z(), Vec3::UnitZ()) * Eigen::AngleAxisd(r.y(), Vec3::UnitY()) *
          Eigen::AngleAxisd(r.x(), Vec3::UnitX()))
      .toRotationMatrix();
}

Vec3 RpyDegFromRotation(const Mat3& R) {
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  const double roll = std::atan2(R(2, 1), R(2, 2));
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  return Vec3(roll, pitch, yaw) * (180.0 / kPi);
}

Transform MakeTransform(const Vec3& translation, const Vec3& rpy_deg) {
  Transform X = Transform::Identity();
  X.linear() = RotationFromRpyDeg(rpy_deg);
  X.translation() = translation;
  return X;
}

Mat3 R_BodyCamera() {
  Mat3 R;
  // Columns: camera x (right) = body -y, camera y (down) = body -z, camera z (forward) = body x.
  R << 0, 0, 1,  //
      -1, 0, 0,  //
      0, -1, 0;
  return R;
}

}  // namespace tofir::core
