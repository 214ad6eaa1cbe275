// The depth-only detector on synthetic clouds: a person-sized column is found where it stands;
// a wall, a support reaching the roof and a low box are not people.
#include "detector/fusion/depth_clusters.h"

#include <gtest/gtest.h>

namespace tofir::detector {
namespace {

// A box of points (a surface grid every 2 cm over its faces' extent) in the vehicle frame.
void AddBox(const core::Vec3& lo, const core::Vec3& hi, std::vector<core::Vec3>* points) {
  for (double x = lo.x(); x <= hi.x() + 1e-9; x += 0.02) {
    for (double y = lo.y(); y <= hi.y() + 1e-9; y += 0.02) {
      for (double z = lo.z(); z <= hi.z() + 1e-9; z += 0.05) points->emplace_back(x, y, z);
    }
  }
}

TEST(DetectDepthClusters, FindsThePersonOnly) {
  // The rig at (4, 0, 2) on the vehicle, axes aligned: rig frame = vehicle frame - (4, 0, 2).
  core::Transform X_VR = core::Transform::Identity();
  X_VR.translation() = core::Vec3(4, 0, 2);
  std::vector<core::Vec3> points_V;
  AddBox({12.0, -0.25, 0.0}, {12.3, 0.25, 1.75}, &points_V);  // a person at x = 12
  AddBox({8.0, 2.4, 0.0}, {30.0, 2.5, 4.0}, &points_V);       // the side wall, to the roof
  AddBox({16.0, -1.5, 0.0}, {16.2, -1.3, 4.0}, &points_V);    // a support to the roof
  AddBox({20.0, 0.5, 0.0}, {20.5, 1.0, 0.5}, &points_V);      // a low box
  AddBox({5.0, -2.0, 0.0}, {29.0, 2.0, 0.0}, &points_V);      // the floor
  DepthCloud cloud;
  cloud.sensor = "tof";
  for (const core::Vec3& p : points_V) cloud.points_R.push_back(X_VR.inverse() * p);
  const std::vector<Detection> d = DetectDepthClusters(cloud, X_VR, DepthClusterConfig{});
  ASSERT_EQ(d.size(), 1u);
  const core::Vec3 p_V = X_VR * d[0].position_R;
  // The mean of the person's points above the floor clearance (0.15 m .. 1.75 m): z ≈ 0.95.
  EXPECT_NEAR(p_V.x(), 12.15, 0.02);
  EXPECT_NEAR(p_V.y(), 0.0, 0.02);
  EXPECT_NEAR(p_V.z(), 0.95, 0.05);
  EXPECT_EQ(d[0].sources, std::vector<std::string>{"tof"});
}

TEST(DepthClusterConfig, CrossKeyRules) {
  DepthClusterConfig c;
  c.min_extent_m = 2.0;  // above max_extent_m = 1.2
  EXPECT_THROW(c.Validate(), core::Error);
}

}  // namespace
}  // namespace tofir::detector
