// The thermal-only foot-point range against the pinhole closed form: a camera at height h
// looking level sees the floor point at distance d on the row v = cy + f h / d.
#include "detector/fusion/ground_plane_ranging.h"

#include <gtest/gtest.h>

namespace tofir::detector {
namespace {

TEST(RangeFromFootPoint, MatchesThePinholeClosedForm) {
  core::SensorCalibration thermal;
  thermal.name = "thermal";
  thermal.intrinsics = core::CameraIntrinsics::FromFov(320, 240, 25, 18.75);
  thermal.X_RS.linear() = core::R_BodyCamera();
  core::Transform X_VR = core::Transform::Identity();
  X_VR.translation() = core::Vec3(4, 0, 2);  // rig 4 m ahead of the rear axle, 2 m up
  const double f = thermal.intrinsics.fy, cy = thermal.intrinsics.cy;
  // A person 20 m ahead of the camera (the floor enters the 18.75° view from 12.1 m on): feet
  // on row cy + f 2 / 20.
  const double v_foot = cy + f * 2.0 / 20.0;
  ThermalDetection roi;
  roi.person = true;
  roi.score = 0.7;
  const int bottom = static_cast<int>(std::lround(v_foot));
  roi.box = cv::Rect(150, bottom - 60, 21, 60);  // rows bottom-60 .. bottom-1, centre column 160
  const std::optional<Detection> d =
      RangeFromFootPoint(roi, 1.0, thermal, X_VR, GroundRangingConfig{});
  ASSERT_TRUE(d.has_value());
  const core::Vec3 p_V = X_VR * d->position_R;
  // The floor point of the lower edge of row `bottom - 1`: v = bottom - 0.5.
  const double expected_d = f * 2.0 / (bottom - 0.5 - cy);
  EXPECT_NEAR(p_V.x(), 4 + expected_d, 1e-6);
  EXPECT_NEAR(p_V.z(), 0.9, 1e-9);
  // The unlimited foot range the fusion checks against: the floor point's horizontal distance
  // from the rig.
  const std::optional<double> range_m = FootPointRange_m(roi, thermal, X_VR);
  ASSERT_TRUE(range_m.has_value());
  EXPECT_NEAR(*range_m, std::hypot(p_V.x() - 4, p_V.y()), 1e-6);
  // Across: the box's centre column u = 150 + 10 = 160 at z = expected_d: y = -(u - cx) z / fx.
  EXPECT_NEAR(p_V.y(), -(160 - thermal.intrinsics.cx) * expected_d / thermal.intrinsics.fx, 1e-6);
  // Along the ray the variance is ((d(v - σ) - d(v + σ)) / 2)²: larger than across.
  const double sigma = GroundRangingConfig{}.foot_sigma_px;
  const double v = bottom - 0.5 - cy;
  const double along = 0.5 * (f * 2.0 / (v - sigma) - f * 2.0 / (v + sigma));
  const core::Mat3 cov_V = X_VR.linear() * d->covariance_R * X_VR.linear().transpose();
  EXPECT_NEAR(std::sqrt(cov_V(0, 0)), along, 0.02 * along);
}

TEST(RangeFromFootPoint, CutFeetGiveNothing) {
  core::SensorCalibration thermal;
  thermal.intrinsics = core::CameraIntrinsics::FromFov(320, 240, 25, 18.75);
  thermal.X_RS.linear() = core::R_BodyCamera();
  core::Transform X_VR = core::Transform::Identity();
  X_VR.translation() = core::Vec3(4, 0, 2);
  ThermalDetection roi;
  roi.person = true;
  roi.box = cv::Rect(150, 180, 20, 60);  // reaches the bottom row 239
  EXPECT_FALSE(RangeFromFootPoint(roi, 0, thermal, X_VR, GroundRangingConfig{}).has_value());
  roi.box = cv::Rect(150, 20, 20, 60);  // feet above the horizon row cy
  EXPECT_FALSE(RangeFromFootPoint(roi, 0, thermal, X_VR, GroundRangingConfig{}).has_value());
}

}  // namespace
}  // namespace tofir::detector
