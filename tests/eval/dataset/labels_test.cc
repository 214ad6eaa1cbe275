#include "eval/dataset/labels.h"

#include <gtest/gtest.h>

#include "scenes/world/mesh.h"

namespace tofir::eval {
namespace {

// A 1 m x 1 m square facing a camera at 5 m covers (f / 5)^2 square pixels: with f = 200 px,
// a 40 x 40 px square. Rasterisation at pixel centres is exact up to the boundary row/column,
// so the count is within 2 * 40 + 1 pixels of 1600.
TEST(Labels, UnoccludedPixelCountMatchesProjectedArea) {
  scenes::Actor actor;
  actor.parts.push_back({"board", scenes::MakePlane(1.0, 1.0), 0});
  // The plane faces +z of its frame; the camera (OpenCV frame) looks along +z from 5 m back.
  const std::vector<core::Transform> X_WP = {
      core::MakeTransform(core::Vec3(0, 0, 5), core::Vec3(0, 0, 0))};
  core::SensorCalibration sensor;
  sensor.intrinsics.width = 200;
  sensor.intrinsics.height = 160;
  sensor.intrinsics.fx = sensor.intrinsics.fy = 200;
  sensor.intrinsics.cx = 99.5;
  sensor.intrinsics.cy = 79.5;
  const int count = UnoccludedPixelCount(actor, X_WP, sensor, core::Transform::Identity());
  EXPECT_NEAR(count, 1600, 81);
}

TEST(Labels, DangerZoneContains) {
  DangerZone zone{2.0, 10.0, 1.5};
  EXPECT_TRUE(zone.Contains(core::Vec3(5, 1.0, 0)));
  EXPECT_FALSE(zone.Contains(core::Vec3(1, 0, 0)));
  EXPECT_FALSE(zone.Contains(core::Vec3(5, -1.6, 0)));
  EXPECT_FALSE(zone.Contains(core::Vec3(10.5, 0, 0)));
}

}  // namespace
}  // namespace tofir::eval
