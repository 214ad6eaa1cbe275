// Pinhole camera with OpenCV's distortion model (k1 k2 p1 p2 k3), shared by the sensors (to make
// rays) and by the detector (to project points with the calibration it believes).
#pragma once

#include <array>
#include <string>

#include "core/math.h"

namespace tofir::core {

struct CameraIntrinsics {
  int width = 0;          // pixels
  int height = 0;         // pixels
  double fx = 0, fy = 0;  // focal lengths in pixels
  double cx = 0, cy = 0;  // principal point in pixels (OpenCV: pixel (u, v) centred at (u, v))
  std::array<double, 5> distortion{};  // OpenCV order: k1 k2 p1 p2 k3

  // Intrinsics from a field of view: fx = (W/2) / tan(hfov/2), principal point at the centre.
  static CameraIntrinsics FromFov(int width, int height, double hfov_deg, double vfov_deg);

  bool HasDistortion() const;
  // Normalised (undistorted) image coordinates -> distorted normalised coordinates.
  Vec2 Distort(const Vec2& xy) const;
  // Inverse of Distort by fixed-point iteration (as OpenCV's undistortPoints).
  Vec2 Undistort(const Vec2& xy_distorted) const;

  // Pixel coordinates (OpenCV convention: the centre of pixel (u, v) is at (u, v)) of a point in
  // the camera frame; returns false when the point is behind the camera.
  bool Project(const Vec3& p_C, Vec2* pixel) const;
  // Unit ray direction in the camera frame through a (sub-)pixel position.
  Vec3 RayDirection(const Vec2& pixel) const;
};

}  // namespace tofir::core
