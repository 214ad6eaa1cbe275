// An analytic scene for range-detector tests and benchmarks: SR4000-sized frames (176 x 144,
// 43.6 x 34.6 deg) ray-cast from a rig 1 m above a floor, with a wall 12 m ahead and a
// person-sized upright cylinder (radius 0.2 m, 1.75 m tall) where asked, and a shape classifier
// trained on frames with the cylinder at six places.
#pragma once

#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/calibration.h"
#include "core/image.h"
#include "detector/range/flying_pixels.h"
#include "detector/range/scan_segments.h"
#include "detector/range/segment_classifier.h"
#include "detector/range/segment_features.h"

namespace tofir::detector::testing {

constexpr double kRadius_m = 0.2, kTop_m = 1.75, kWall_m = 12.0, kRigHeight_m = 1.0;

inline core::SensorCalibration Camera() {
  core::SensorCalibration c;
  c.name = "tof";
  c.intrinsics = core::CameraIntrinsics::FromFov(176, 144, 43.6, 34.6);
  // Camera axes (x right, y down, z forward) in the rig frame (x forward, y left, z up).
  Eigen::Matrix3d R;
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  c.X_RS.linear() = R;
  return c;
}

inline core::Transform Mounting() {
  core::Transform X_VR = core::Transform::Identity();
  X_VR.translation() = core::Vec3(0, 0, kRigHeight_m);
  return X_VR;
}

// The nearest hit along a ray from o in direction d (vehicle frame): floor, wall, cylinder.
// Sets *on_person when the cylinder is hit.
inline double CastRay(const core::Vec3& o, const core::Vec3& d,
                      const std::optional<Eigen::Vector2d>& c, bool* on_person) {
  double t = std::numeric_limits<double>::infinity();
  if (d.z() < 0) t = std::min(t, -o.z() / d.z());
  if (d.x() > 0) t = std::min(t, (kWall_m - o.x()) / d.x());
  *on_person = false;
  if (!c) return t;
  const Eigen::Vector2d oc = o.head<2>() - *c, dd = d.head<2>();
  const double a = dd.squaredNorm(), b = 2 * oc.dot(dd),
               q = oc.squaredNorm() - kRadius_m * kRadius_m;
  const double disc = b * b - 4 * a * q;
  if (disc < 0 || a == 0) return t;
  const double tc = (-b - std::sqrt(disc)) / (2 * a);
  const double z = o.z() + tc * d.z();
  if (tc > 0 && tc < t && z >= 0 && z <= kTop_m) {
    *on_person = true;
    return tc;
  }
  return t;
}

struct Frame {
  core::ImageF points_C;
  core::ImageU8 person;  // 1 on the cylinder
};

inline Frame Render(const std::optional<Eigen::Vector2d>& cylinder) {
  const core::SensorCalibration cam = Camera();
  const core::Transform X_VC = Mounting() * cam.X_RS, X_CV = X_VC.inverse();
  Frame f{core::ImageF(176, 144, 3), core::ImageU8(176, 144)};
  for (int v = 0; v < 144; ++v) {
    for (int u = 0; u < 176; ++u) {
      const core::Vec3 d = X_VC.linear() * cam.intrinsics.RayDirection(core::Vec2(u, v));
      bool on_person = false;
      const double t = CastRay(X_VC.translation(), d, cylinder, &on_person);
      const core::Vec3 p_C = X_CV * (X_VC.translation() + t * d);
      for (int k = 0; k < 3; ++k) f.points_C.at(u, v, k) = static_cast<float>(p_C(k));
      f.person.at(u, v) = on_person;
    }
  }
  return f;
}

// The shape classifier trained on the cylinder at (4, 0), (5, -1), (6, 1), (7, 0.5), (8, -0.5)
// and (10, 0): a segment is the cylinder's when at least half its pixels are.
inline SegmentClassifier TrainOnCylinders(const ScanSegmentConfig& segments = {}) {
  const core::Transform X_VC = Mounting() * Camera().X_RS;
  std::vector<LabelledSegment> training;
  const std::vector<Eigen::Vector2d> places = {{4, 0},   {5, -1},   {6, 1},
                                               {7, 0.5}, {8, -0.5}, {10, 0}};
  for (const Eigen::Vector2d& place : places) {
    const Frame f = Render(place);
    const core::ImageU8 kept = KeptPixels(f.points_C, FlyingPixelConfig{});
    for (const ScanSegment& s : ScanSegments(f.points_C, kept, segments)) {
      LabelledSegment l;
      l.features = SegmentFeatures(f.points_C, s, RangeFeatureSet::kShape, nullptr);
      int on = 0;
      for (int k = 0; k < s.size(); ++k) on += f.person.at(s.X(k), s.Y(k));
      l.height_m = (X_VC * SegmentCentroid(f.points_C, s)).z();
      l.label = 2 * on >= s.size();
      training.push_back(l);
    }
  }
  return TrainSegmentClassifier(training, RangeFeatureSet::kShape, {0.5, 1.0, 1.5}, {});
}

}  // namespace tofir::detector::testing
