// The depth edge rules of detector/registration/tof_edges.h on hand-made ToF images: a board
// in front of a wall, a phase wrap, a saturated neighbour, a mixed pixel.
#include "detector/registration/tof_edges.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace tofir::detector {
namespace {

constexpr int kW = 40, kH = 30;
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// Pixel (x, y) at depth z (NaN: none, untrusted), amplitude 1e4 / r^2.
void SetDepth(ToFMeasurements* tof, int x, int y, float z) {
  if (!std::isfinite(z)) {
    for (int c = 0; c < 3; ++c) tof->points_C.at(x, y, c) = kNaN;
    tof->confidence.at(x, y) = 0;
    return;
  }
  const core::Vec3 d = tof->intrinsics.RayDirection(core::Vec2(x, y));
  const core::Vec3 p = z * d / d.z();
  for (int c = 0; c < 3; ++c) tof->points_C.at(x, y, c) = static_cast<float>(p[c]);
  tof->amplitude.at(x, y) = static_cast<float>(1e4 / p.squaredNorm());
  tof->confidence.at(x, y) = 1;
}

// Columns x < 20 at z = 2 m (the board), the others at `wall_z` (NaN: no depth), all trusted,
// amplitude 1 / r^2 (one reflectance), offset 100 everywhere.
ToFMeasurements BoardBeforeWall(float wall_z) {
  ToFMeasurements tof;
  tof.intrinsics = core::CameraIntrinsics::FromFov(kW, kH, 40, 30);
  tof.points_C = core::ImageF(kW, kH, 3, kNaN);
  tof.amplitude = core::ImageF(kW, kH);
  tof.confidence = core::ImageF(kW, kH, 1, 1.0f);
  tof.offset = core::ImageF(kW, kH, 1, 100.0f);
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) SetDepth(&tof, x, y, x < 20 ? 2.0f : wall_z);
  }
  return tof;
}

TEST(DepthEdgePoints, TheBoardsBorderOnTheBoundaryBetweenThePixels) {
  const ToFMeasurements tof = BoardBeforeWall(4.0f);
  const std::vector<EdgePoint> edges = DepthEdgePoints(tof, ToFEdgeOptions{});
  ASSERT_EQ(edges.size(), static_cast<std::size_t>(kH));  // column 19, every row
  for (const EdgePoint& e : edges) {
    EXPECT_NEAR(e.p_C.z(), 2.0, 1e-6);
    // Halfway between the centres of columns 19 and 20.
    const double u = tof.intrinsics.fx * e.p_C.x() / e.p_C.z() + tof.intrinsics.cx;
    EXPECT_NEAR(u, 19.5, 1e-6);
  }
}

TEST(DepthEdgePoints, AJumpOfTheUnambiguousRangeIsAWrapNotAnEdge) {
  ToFMeasurements tof = BoardBeforeWall(4.0f);
  tof.unambiguous_range_m = 2.0;  // the radial step is 2.0-2.1 m
  EXPECT_TRUE(DepthEdgePoints(tof, ToFEdgeOptions{}).empty());
  tof.unambiguous_range_m = 5.0;
  EXPECT_EQ(DepthEdgePoints(tof, ToFEdgeOptions{}).size(), static_cast<std::size_t>(kH));
}

TEST(DepthEdgePoints, NoDepthIsAnEdgeOnlyForLackOfLight) {
  ToFMeasurements tof = BoardBeforeWall(kNaN);
  EXPECT_EQ(DepthEdgePoints(tof, ToFEdgeOptions{}).size(), static_cast<std::size_t>(kH));
  // Saturated: the invalid pixels received more light than the board.
  for (int y = 0; y < kH; ++y) {
    for (int x = 20; x < kW; ++x) tof.offset.at(x, y) = 5000;
  }
  EXPECT_TRUE(DepthEdgePoints(tof, ToFEdgeOptions{}).empty());
}

TEST(DepthEdgePoints, AMixedPixelIsNoEdgeButTheSurfaceBesideItIs) {
  ToFMeasurements tof = BoardBeforeWall(4.0f);
  for (int y = 0; y < kH; ++y) SetDepth(&tof, 20, y, 3.0f);  // between board and wall
  const std::vector<EdgePoint> edges = DepthEdgePoints(tof, ToFEdgeOptions{});
  ASSERT_EQ(edges.size(), static_cast<std::size_t>(kH));
  for (const EdgePoint& e : edges) EXPECT_NEAR(e.p_C.z(), 2.0, 1e-6);
}

TEST(DepthEdgePoints, UntrustedOrDarkPixelsAreNoEdges) {
  ToFMeasurements tof = BoardBeforeWall(4.0f);
  for (int y = 0; y < kH; ++y) tof.confidence.at(19, y) = 0.5f;  // below 0.8
  EXPECT_TRUE(DepthEdgePoints(tof, ToFEdgeOptions{}).empty());
  tof = BoardBeforeWall(4.0f);
  // A r^2 a tenth of the others: a surface beyond the unambiguous range read as near.
  for (int y = 0; y < kH; ++y) tof.amplitude.at(19, y) *= 0.1f;
  EXPECT_TRUE(DepthEdgePoints(tof, ToFEdgeOptions{}).empty());
}

}  // namespace
}  // namespace tofir::detector
