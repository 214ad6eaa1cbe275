// Fusion to 3D on synthetic clouds with known answers: the nearest dominant mode of an ROI's
// ranges, and the fused position of a person-shaped point patch in front of a wall.
#include "detector/fusion/thermal_depth_fusion.h"

#include <gtest/gtest.h>

#include "core/rng.h"

namespace tofir::detector {
namespace {

// A thermal camera at the rig origin looking along the rig's x (OpenCV axes: z forward = rig x).
core::SensorCalibration ThermalCamera() {
  core::SensorCalibration c;
  c.name = "thermal";
  c.intrinsics = core::CameraIntrinsics::FromFov(320, 240, 25, 18.75);
  c.X_RS.linear() = core::R_BodyCamera();
  return c;
}

TEST(NearestDominantMode, PicksTheNearestStrongPeakNotTheLargest) {
  // 40 ranges at 8.0-8.2 m (the person), 100 at 12.0-12.2 m (the wall behind), 2 stray
  // returns at 5 m (below mode_fraction = 0.3 of the wall's bin): the person's mode.
  std::vector<double> ranges;
  for (int i = 0; i < 40; ++i) ranges.push_back(8.0 + 0.005 * i);
  for (int i = 0; i < 100; ++i) ranges.push_back(12.0 + 0.002 * i);
  ranges.push_back(5.0);
  ranges.push_back(5.01);
  const FusionConfig config;
  const double mode = NearestDominantMode(ranges, config);
  EXPECT_NEAR(mode, 8.1, 0.1);
  EXPECT_LT(NearestDominantMode({}, config), 0);
}

TEST(PointStatistics, MeanAndSampleCovarianceWithFloor) {
  // Points (0,0,0), (2,0,0): mean (1,0,0), sample variance in x = 2, plus 0.1² floor.
  core::Vec3 mean;
  core::Mat3 cov;
  PointStatistics({core::Vec3(0, 0, 0), core::Vec3(2, 0, 0)}, 0.1, &mean, &cov);
  EXPECT_NEAR(mean.x(), 1.0, 1e-12);
  EXPECT_NEAR(cov(0, 0), 2.0 + 0.01, 1e-12);
  EXPECT_NEAR(cov(1, 1), 0.01, 1e-12);
}

TEST(FuseThermalWithDepth, PlacesThePersonNotTheWallBehind) {
  // A person: a 0.5 m x 1.7 m patch of points at x = 8 m (± 1 cm noise, as a ToF at 8 m),
  // centred on y = 0.3, z from -1.0 to 0.7 (rig 1 m above the floor); the wall at x = 12 m fills
  // the rest of the view. The ROI is the person's projected box grown by 4 px.
  DepthCloud cloud;
  cloud.sensor = "tof";
  cloud.time_s = 0.5;
  core::Rng rng(5);
  for (double y = -3; y <= 3; y += 0.02) {
    for (double z = -1.0; z <= 2.0; z += 0.02) {
      const bool person = std::abs(y - 0.3) <= 0.25 && z <= 0.7;
      const double x = person ? 8.0 + 0.01 * rng.Normal() : 12.0;
      cloud.points_R.emplace_back(x, y, z);
    }
  }
  const core::SensorCalibration thermal = ThermalCamera();
  core::Vec2 a, b;
  ASSERT_TRUE(thermal.intrinsics.Project(thermal.X_RS.inverse() * core::Vec3(8, 0.55, 0.7), &a));
  ASSERT_TRUE(thermal.intrinsics.Project(thermal.X_RS.inverse() * core::Vec3(8, 0.05, -1.0), &b));
  ThermalDetection roi;
  roi.box = cv::Rect(static_cast<int>(a.x()) - 4, static_cast<int>(a.y()) - 4,
                     static_cast<int>(b.x() - a.x()) + 8, static_cast<int>(b.y() - a.y()) + 8);
  roi.person = true;
  roi.score = 0.9;
  ThermalDetection not_person = roi;
  not_person.person = false;
  const std::vector<Detection> d =
      FuseThermalWithDepth({roi, not_person}, 0.49, thermal, cloud, FusionConfig{});
  ASSERT_EQ(d.size(), 1u);
  // The mean of the person's points: x = 8 within the noise's standard error, y = 0.3, z = -0.15
  // (the patch's centre), each within a grid step.
  EXPECT_NEAR(d[0].position_R.x(), 8.0, 0.01);
  EXPECT_NEAR(d[0].position_R.y(), 0.3, 0.02);
  EXPECT_NEAR(d[0].position_R.z(), -0.15, 0.02);
  // The spread is the patch's: σ_y = 0.5 / sqrt(12), σ_z = 1.7 / sqrt(12), σ_x = noise (+ floor).
  EXPECT_NEAR(std::sqrt(d[0].covariance_R(1, 1)), std::hypot(0.5 / std::sqrt(12.0), 0.05), 0.02);
  EXPECT_NEAR(std::sqrt(d[0].covariance_R(2, 2)), std::hypot(1.7 / std::sqrt(12.0), 0.05), 0.03);
  EXPECT_NEAR(std::sqrt(d[0].covariance_R(0, 0)), std::hypot(0.01, 0.05), 0.005);
  EXPECT_EQ(d[0].sources, (std::vector<std::string>{"thermal", "tof"}));
  EXPECT_EQ(d[0].exposure_times_s, (std::vector<double>{0.49, 0.5}));
  EXPECT_DOUBLE_EQ(d[0].score, 0.9);
}

TEST(FuseThermalWithDepth, UnwrapsAToFReadingByTheRoiHeight) {
  // A person 12 m ahead read by a ToF whose readings wrap at 5 m: their points appear at 2 m.
  // The ROI is as tall as a 1.75 m person at 12 m (f H / 12 rows): two wraps, back to 12 m.
  const core::SensorCalibration thermal = ThermalCamera();
  DepthCloud cloud;
  cloud.sensor = "tof";
  cloud.unambiguous_range_m = 5.0;
  for (double y = -0.25; y <= 0.25; y += 0.02) {
    for (double z = -1.0; z <= 0.7; z += 0.02) {
      cloud.points_R.push_back(core::Vec3(12, y, z) * (2.0 / 12.0));  // along the ray, at 1/6
    }
  }
  ThermalDetection roi;
  const int rows = static_cast<int>(std::lround(thermal.intrinsics.fy * 1.75 / 12.0));
  const int top = static_cast<int>(thermal.intrinsics.cy) - rows / 2;
  roi.box = cv::Rect(140, top, 40, rows);
  roi.person = true;
  const FusionConfig config;
  const double fy = thermal.intrinsics.fy;
  EXPECT_EQ(WrapCount(2.0, roi.box, fy, 5.0, config), 2);
  EXPECT_EQ(WrapCount(2.0, roi.box, fy, 0.0, config), 0);  // no ambiguity
  // A 14-row hot patch would be a person at f H / 14 (~90 m for this camera): beyond every wrap
  // within the 20 m reach (2, 7, 12, 17 m) by more than R_u / 2, so no position.
  EXPECT_FALSE(WrapCount(2.0, cv::Rect(140, 20, 19, 14), fy, 5.0, config).has_value());
  // Just within reach: a person at 17 m (three wraps) still unwraps.
  const int rows17 = static_cast<int>(std::lround(fy * 1.75 / 17.0));
  EXPECT_EQ(WrapCount(2.0, cv::Rect(140, 60, 20, rows17), fy, 5.0, config), 3);
  const std::vector<Detection> d = FuseThermalWithDepth({roi}, 0, thermal, cloud, config);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_NEAR(d[0].position_R.x(), 12.0, 0.05);
}

TEST(FuseThermalWithDepth, NoPointsNoDetection) {
  ThermalDetection roi;
  roi.box = cv::Rect(100, 100, 20, 40);
  roi.person = true;
  DepthCloud empty;
  EXPECT_TRUE(FuseThermalWithDepth({roi}, 0, ThermalCamera(), empty, FusionConfig{}).empty());
}

TEST(FusionConfig, RangesComeFromTheSchema) {
  FusionConfig c;
  c.mode_fraction = 1.5;
  try {
    c.Validate();
    FAIL() << "accepted mode_fraction 1.5";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("detector.fusion.mode_fraction"), std::string::npos);
  }
}

}  // namespace
}  // namespace tofir::detector
