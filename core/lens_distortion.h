// OpenCV's lens distortion polynomial (k1 k2 p1 p2 k3) on normalised image coordinates, inline so
// that a loop projecting many points vectorises; CameraIntrinsics::Distort is this.
#pragma once

#include <array>

namespace tofir::core {

// Undistorted normalised coordinates (x, y) -> distorted (*x_d, *y_d); `k` in OpenCV order.
inline void DistortNormalised(const std::array<double, 5>& k, double x, double y, double* x_d,
                              double* y_d) {
  const double k1 = k[0], k2 = k[1], p1 = k[2], p2 = k[3], k3 = k[4];
  const double r2 = x * x + y * y;
  const double radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
  *x_d = x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x);
  *y_d = y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y;
}

}  // namespace tofir::core
