// The infrared samples a frame's detector computes once (InfraredSamples, a row at a time so that
// the projection vectorises) against their definition, written out here with the library's
// per-point projection: CameraIntrinsics::Project of the point in the thermal camera frame, the
// nearest pixel by std::lround, NaN for an invalid point, one behind the camera or outside the
// image. Through a distorted thermal camera (all five OpenCV coefficients), offset and turned
// from the ToF camera, on a frame with holes, and with buffers left from a frame of another size.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "detector/range/segment_features.h"
#include "tests/detector/range/analytic_range_scene.h"

namespace tofir::detector {
namespace {

float Definition(const core::ImageF& points_C, int x, int y, const InfraredImage& ir) {
  const float none = std::numeric_limits<float>::quiet_NaN();
  const core::Vec3 p_C(points_C.at(x, y, 0), points_C.at(x, y, 1), points_C.at(x, y, 2));
  core::Vec2 pixel;
  if (!p_C.allFinite() || !ir.thermal.intrinsics.Project(ir.X_TC * p_C, &pixel)) return none;
  const long u = std::lround(pixel.x()), v = std::lround(pixel.y());
  if (u < 0 || v < 0 || u >= ir.brightness.width() || v >= ir.brightness.height()) return none;
  return ir.brightness.at(static_cast<int>(u), static_cast<int>(v));
}

bool SameBits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

core::SensorCalibration DistortedThermalCamera() {
  core::SensorCalibration c = testing::Camera();
  c.name = "thermal";
  c.intrinsics = core::CameraIntrinsics::FromFov(160, 120, 40, 30);  // narrower: some fall out
  c.intrinsics.distortion = {-0.21, 0.08, 0.0015, -0.002, -0.01};
  c.X_RS.translation() = core::Vec3(0.02, 0.06, -0.03);
  c.X_RS.linear() =
      c.X_RS.linear() *
      Eigen::AngleAxisd(0.05, core::Vec3(0.3, 1, 0.2).normalized()).toRotationMatrix();
  return c;
}

TEST(InfraredSamples, AreTheDefinitionBitForBit) {
  std::mt19937 rng(11);
  std::normal_distribution<double> normal(0, 1);
  core::ImageF points = testing::Render(Eigen::Vector2d(4, 0.5)).points_C;
  for (int k = 0; k < 400; ++k) {  // holes, and points behind the thermal camera
    const std::size_t i = 3 * (rng() % (points.size() / 3));
    const float hole = k % 2 == 0 ? std::numeric_limits<float>::quiet_NaN() : -1.f;
    points.values()[i + 2] = hole;
  }
  core::ThermalFrame frame;
  frame.temperature_K = core::ImageF(160, 120);
  for (float& t : frame.temperature_K.values()) t = static_cast<float>(300 + 4 * normal(rng));
  frame.temperature_K.at(80, 60) = std::numeric_limits<float>::quiet_NaN();
  const InfraredImage ir =
      InfraredImage::FromFrame(frame, testing::Camera(), DistortedThermalCamera());
  // A buffer left from another frame size, then one of this size, reused.
  core::ImageF samples(7, 5, 1, 1.f);
  for (int pass = 0; pass < 2; ++pass) {
    InfraredSamples(points, ir, &samples);
    ASSERT_EQ(samples.width(), points.width());
    ASSERT_EQ(samples.height(), points.height());
    int inside = 0, outside = 0;
    for (int y = 0; y < points.height(); ++y) {
      for (int x = 0; x < points.width(); ++x) {
        const float expected = Definition(points, x, y, ir);
        ASSERT_TRUE(SameBits(samples.at(x, y), expected)) << x << " " << y;
        (std::isnan(expected) ? outside : inside) += 1;
      }
    }
    EXPECT_GT(inside, 1000);  // both cases are exercised
    EXPECT_GT(outside, 1000);
  }
}

// A relative (counts) frame read into the image a radiometric frame left: what a fresh one reads.
TEST(InfraredSamples, AReusedThermalImageIsAFreshOne) {
  core::ThermalFrame radiometric, relative;
  radiometric.temperature_K = core::ImageF(160, 120, 1, 305.f);
  relative.counts = core::ImageU16(160, 120);
  for (std::size_t i = 0; i < relative.counts.size(); ++i) {
    relative.counts.values()[i] = static_cast<uint16_t>(8000 + (i * 7919) % 601);
  }
  const core::SensorCalibration thermal = DistortedThermalCamera();
  InfraredImage reused = InfraredImage::FromFrame(radiometric, testing::Camera(), thermal);
  InfraredImage::FromFrame(relative, testing::Camera(), thermal, &reused);
  const InfraredImage fresh = InfraredImage::FromFrame(relative, testing::Camera(), thermal);
  EXPECT_EQ(reused.brightness.values(), fresh.brightness.values());
  EXPECT_EQ(reused.mean, fresh.mean);
  EXPECT_EQ(reused.variance, fresh.variance);
  EXPECT_TRUE(reused.X_TC.isApprox(fresh.X_TC, 0.0));
}

}  // namespace
}  // namespace tofir::detector
