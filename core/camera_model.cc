#include "core/camera_model.h"

#include <cmath>

#include "core/lens_distortion.h"

namespace tofir::core {

CameraIntrinsics CameraIntrinsics::FromFov(int width, int height, double hfov_deg,
                                           double vfov_deg) {
  CameraIntrinsics k;
  k.width = width;
  k.height = height;
  k.fx = 0.5 * width / std::tan(0.5 * DegToRad(hfov_deg));
  k.fy = 0.5 * height / std::tan(0.5 * DegToRad(vfov_deg));
  k.cx = 0.5 * width - 0.5;
  k.cy = 0.5 * height - 0.5;
  return k;
}

bool CameraIntrinsics::HasDistortion() const {
  for (double d : distortion) {
    if (d != 0.0) return true;
  }
  return false;
}

Vec2 CameraIntrinsics::Distort(const Vec2& xy) const {
  Vec2 d;
  DistortNormalised(distortion, xy.x(), xy.y(), &d.x(), &d.y());
  return d;
}

Vec2 CameraIntrinsics::Undistort(const Vec2& xy_distorted) const {
  if (!HasDistortion()) return xy_distorted;
  const double k1 = distortion[0], k2 = distortion[1], p1 = distortion[2], p2 = distortion[3],
               k3 = distortion[4];
  Vec2 xy = xy_distorted;
  // Fixed-point iteration; converges for the moderate distortion of real lenses.
  for (int i = 0; i < 20; ++i) {
    const double x = xy.x(), y = xy.y();
    const double r2 = x * x + y * y;
    const double radial = 1 + r2 * (k1 + r2 * (k2 + r2 * k3));
    const double dx = 2 * p1 * x * y + p2 * (r2 + 2 * x * x);
    const double dy = p1 * (r2 + 2 * y * y) + 2 * p2 * x * y;
    xy = Vec2((xy_distorted.x() - dx) / radial, (xy_distorted.y() - dy) / radial);
  }
  return xy;
}

bool CameraIntrinsics::Project(const Vec3& p_C, Vec2* pixel) const {
  if (p_C.z() <= 0) return false;
  const Vec2 d = Distort(Vec2(p_C.x() / p_C.z(), p_C.y() / p_C.z()));
  *pixel = Vec2(fx * d.x() + cx, fy * d.y() + cy);
  return true;
}

Vec3 CameraIntrinsics::RayDirection(const Vec2& pixel) const {
  const Vec2 xy = Undistort(Vec2((pixel.x() - cx) / fx, (pixel.y() - cy) / fy));
  return Vec3(xy.x(), xy.y(), 1.0).normalized();
}

}  // namespace tofir::core
