// Tests of the camera stage's ray tables (sensor_models/camera/ray_tables.h): table shapes, the
// pixel centres and footprint corners of a distorted camera project back onto their image points,
// and a margin shifts the tables without changing any direction.
#include "sensor_models/camera/ray_tables.h"

#include <gtest/gtest.h>

#include <vector>

namespace tofir::sensors {
namespace {

core::CameraIntrinsics Distorted() {
  core::CameraIntrinsics k = core::CameraIntrinsics::FromFov(16, 12, 40.0, 30.0);
  k.distortion = {-0.2, 0.05, 0.001, -0.002, 0.0};
  return k;
}

TEST(RayTablesTest, DirectionsProjectOntoTheirImagePoints) {
  const core::CameraIntrinsics k = Distorted();
  const std::vector<core::Vec3> centre = PixelCentreDirections(k);
  const std::vector<core::Vec3> corner = FootprintCornerDirections(k);
  ASSERT_EQ(centre.size(), 16u * 12u);
  ASSERT_EQ(corner.size(), 17u * 13u);
  // Tolerance: Undistort's fixed-point iteration converges to ~1e-9 px on this mild distortion.
  for (int v = 0; v < 12; ++v) {
    for (int u = 0; u < 16; ++u) {
      core::Vec2 px;
      ASSERT_TRUE(k.Project(centre[v * 16 + u], &px));
      EXPECT_NEAR(centre[v * 16 + u].norm(), 1.0, 1e-12);
      EXPECT_NEAR(px.x(), u, 1e-6);
      EXPECT_NEAR(px.y(), v, 1e-6);
      // Corner (u, v) of the table is the top-left corner of pixel (u, v).
      ASSERT_TRUE(k.Project(corner[v * 17 + u], &px));
      EXPECT_NEAR(px.x(), u - 0.5, 1e-6);
      EXPECT_NEAR(px.y(), v - 0.5, 1e-6);
    }
  }
}

TEST(RayTablesTest, MarginShiftsTheTables) {
  const core::CameraIntrinsics k = Distorted();
  const int m = 3, Wp = 16 + 2 * m, Hp = 12 + 2 * m;
  const std::vector<core::Vec3> centre = PixelCentreDirections(k),
                                grown_centre = PixelCentreDirections(k, m);
  const std::vector<core::Vec3> corner = FootprintCornerDirections(k),
                                grown_corner = FootprintCornerDirections(k, m);
  ASSERT_EQ(grown_centre.size(), static_cast<std::size_t>(Wp * Hp));
  ASSERT_EQ(grown_corner.size(), static_cast<std::size_t>((Wp + 1) * (Hp + 1)));
  // The image's own pixels sit m in from the grown image's border, bit for bit.
  for (int v = 0; v < 12; ++v) {
    for (int u = 0; u < 16; ++u) {
      EXPECT_EQ(grown_centre[(v + m) * Wp + u + m], centre[v * 16 + u]);
      EXPECT_EQ(grown_corner[(v + m) * (Wp + 1) + u + m], corner[v * 17 + u]);
    }
  }
}

}  // namespace
}  // namespace tofir::sensors
