#include "core/camera_model.h"

#include <gtest/gtest.h>

#include <opencv2/calib3d.hpp>

namespace tofir::core {
namespace {

CameraIntrinsics DistortedCamera() {
  CameraIntrinsics k = CameraIntrinsics::FromFov(320, 240, 25.0, 18.8);
  k.distortion = {-0.21, 0.08, 0.0012, -0.0007, -0.01};
  return k;
}

// Independent check: OpenCV's projectPoints on the same intrinsics and distortion.
TEST(CameraModel, ProjectMatchesOpenCv) {
  const CameraIntrinsics k = DistortedCamera();
  std::vector<cv::Point3d> points;
  for (double x = -0.8; x <= 0.8; x += 0.2) {
    for (double y = -0.6; y <= 0.6; y += 0.2) points.emplace_back(x, y, 2.0);
  }
  const cv::Matx33d K(k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
  const std::vector<double> dist(k.distortion.begin(), k.distortion.end());
  std::vector<cv::Point2d> expected;
  cv::projectPoints(points, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, dist, expected);
  for (std::size_t i = 0; i < points.size(); ++i) {
    Vec2 pixel;
    ASSERT_TRUE(k.Project(Vec3(points[i].x, points[i].y, points[i].z), &pixel));
    EXPECT_NEAR(pixel.x(), expected[i].x, 1e-9);
    EXPECT_NEAR(pixel.y(), expected[i].y, 1e-9);
  }
}

// Rays through pixels project back onto the same pixels (undistortion inverts distortion to
// well below a thousandth of a pixel for this lens).
TEST(CameraModel, RayDirectionInvertsProject) {
  const CameraIntrinsics k = DistortedCamera();
  for (double u = 0; u < k.width; u += 31.5) {
    for (double v = 0; v < k.height; v += 23.25) {
      const Vec3 d = k.RayDirection(Vec2(u, v));
      EXPECT_NEAR(d.norm(), 1.0, 1e-12);
      Vec2 back;
      ASSERT_TRUE(k.Project(3.0 * d, &back));
      EXPECT_NEAR(back.x(), u, 1e-4);
      EXPECT_NEAR(back.y(), v, 1e-4);
    }
  }
}

TEST(CameraModel, FovGivesFocalLength) {
  // SR4000: 176 px over 43.6 deg -> fx = 88 / tan(21.8 deg) = 220.0 px.
  const CameraIntrinsics k = CameraIntrinsics::FromFov(176, 144, 43.6, 34.6);
  EXPECT_NEAR(k.fx, 88.0 / std::tan(DegToRad(21.8)), 1e-9);
  EXPECT_NEAR(k.fx, 220.0, 0.1);
  Vec2 p;
  ASSERT_TRUE(k.Project(Vec3(0, 0, 1), &p));
  EXPECT_NEAR(p.x(), 87.5, 1e-12);
  EXPECT_FALSE(k.Project(Vec3(0, 0, -1), &p));
}

}  // namespace
}  // namespace tofir::core
