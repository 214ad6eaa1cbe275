// Segment features against closed forms: a fronto-parallel and a tilted line, a parabola's
// rect-kernel samples and fits, a cylinder's bulge, and the infrared features on a two-level
// thermal image seen through an identity registration.
#include "detector/range/segment_features.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace tofir::detector {
namespace {

// One row of n points at x = x0 + i dx, z = z(x) (y = 0).
template <class Z>
core::ImageF Row(int n, double x0, double dx, Z z) {
  core::ImageF p(n, 1, 3);
  for (int i = 0; i < n; ++i) {
    const double x = x0 + i * dx;
    p.at(i, 0, 0) = static_cast<float>(x);
    p.at(i, 0, 1) = 0.f;
    p.at(i, 0, 2) = static_cast<float>(z(x));
  }
  return p;
}

ScanSegment WholeRow(int n) { return {ScanAxis::kRow, 0, 0, n}; }

std::size_t Index(const std::string& name, RangeFeatureSet set) {
  const std::vector<std::string> names = SegmentFeatureNames(set);
  return static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
}

TEST(SegmentFeatures, NamesMatchTheVector) {
  const core::ImageF p = Row(20, -0.2, 0.02, [](double) { return 4.0; });
  EXPECT_EQ(SegmentFeatures(p, WholeRow(20), RangeFeatureSet::kShape, nullptr).size(),
            static_cast<Eigen::Index>(SegmentFeatureNames(RangeFeatureSet::kShape).size()));
  EXPECT_EQ(SegmentFeatureNames(RangeFeatureSet::kShape).size(), 18u);
  EXPECT_EQ(SegmentFeatureNames(RangeFeatureSet::kShapeAndInfrared).size(), 27u);
}

// A wall at 4 m across 0.4 m (21 points): samples all 4 (0 after the mean), line (0, 4),
// quadratic (0, 0, 4), halves at pi, width 0.4 m.
TEST(SegmentFeatures, FlatSegment) {
  const core::ImageF p = Row(21, -0.2, 0.02, [](double) { return 4.0; });
  const Eigen::VectorXd f = SegmentFeatures(p, WholeRow(21), RangeFeatureSet::kShape, nullptr);
  for (int k = 0; k < kDepthSamples; ++k) EXPECT_NEAR(f(k), 0.0, 1e-6);
  const auto at = [&](const char* n) { return f(Index(n, RangeFeatureSet::kShape)); };
  EXPECT_NEAR(at("width"), 0.4, 1e-6);
  EXPECT_NEAR(at("width_sq"), 0.16, 1e-6);
  EXPECT_NEAR(at("line_slope"), 0.0, 1e-6);
  EXPECT_NEAR(at("line_intercept"), 4.0, 1e-6);
  EXPECT_NEAR(at("quad_a2"), 0.0, 1e-4);
  EXPECT_NEAR(at("quad_a0"), 4.0, 1e-6);
  EXPECT_NEAR(at("halves_angle"), M_PI, 1e-5);
}

// z = 3 + 0.5 x over x in [-0.3, 0.3]: the samples rise by 0.5 per metre; the halves are one
// line (pi); the width is the 3D chord sqrt(0.6^2 + 0.3^2).
TEST(SegmentFeatures, TiltedSegment) {
  const core::ImageF p = Row(61, -0.3, 0.01, [](double x) { return 3.0 + 0.5 * x; });
  const Eigen::VectorXd f = SegmentFeatures(p, WholeRow(61), RangeFeatureSet::kShape, nullptr);
  const auto at = [&](const char* n) { return f(Index(n, RangeFeatureSet::kShape)); };
  EXPECT_NEAR(at("line_slope"), 0.5, 1e-5);
  EXPECT_NEAR(at("line_intercept"), 3.0, 1e-5);
  EXPECT_NEAR(at("halves_angle"), M_PI, 1e-4);
  EXPECT_NEAR(at("width"), std::hypot(0.6, 0.3), 1e-5);
  // The outer bins' points sit about 0.54 m apart (the bin centres'), within two spacings.
  EXPECT_NEAR(f(9) - f(0), 0.5 * 0.54, 0.5 * 0.02);
}

// z = 4 + 2 x² with dense, even points: a rect-kernel bin of width h centred at u averages to
// 4 + 2 (u² + h² / 12), so the quadratic through the samples is 2 u² + 0 u + 4 + h² / 6.
TEST(SegmentFeatures, ParabolaSamplesAndFit) {
  const double half = 0.25, h = 2 * half / kDepthSamples;
  const core::ImageF p = Row(2001, -half, 2 * half / 2000, [](double x) { return 4 + 2 * x * x; });
  const Eigen::VectorXd f = SegmentFeatures(p, WholeRow(2001), RangeFeatureSet::kShape, nullptr);
  const auto at = [&](const char* n) { return f(Index(n, RangeFeatureSet::kShape)); };
  EXPECT_NEAR(at("quad_a2"), 2.0, 2e-3);
  EXPECT_NEAR(at("quad_a1"), 0.0, 1e-4);
  EXPECT_NEAR(at("quad_a0"), 4 + h * h / 6, 1e-4);
  // The samples less their mean: 2 u_k² less the mean of 2 u_k².
  double mean_sq = 0;
  for (int k = 0; k < kDepthSamples; ++k)
    mean_sq += std::pow(-half + (k + 0.5) * h, 2) / kDepthSamples;
  for (int k = 0; k < kDepthSamples; ++k) {
    EXPECT_NEAR(f(k), 2 * (std::pow(-half + (k + 0.5) * h, 2) - mean_sq), 1e-4) << k;
  }
}

// The front of a 0.2 m radius cylinder 5 m away bulges towards the camera: halves_angle below pi;
// a hollow (the inside of a duct) above.
TEST(SegmentFeatures, BulgeAndHollow) {
  const auto angle = [](double sign) {
    const core::ImageF p =
        Row(41, -0.16, 0.008, [sign](double x) { return 5.0 - sign * std::sqrt(0.04 - x * x); });
    const Eigen::VectorXd f = SegmentFeatures(p, WholeRow(41), RangeFeatureSet::kShape, nullptr);
    return f(Index("halves_angle", RangeFeatureSet::kShape));
  };
  EXPECT_LT(angle(1), M_PI - 0.5);
  EXPECT_GT(angle(-1), M_PI + 0.5);
}

// A thermal camera at the ToF camera's place with its intrinsics: the left half of the image
// at 300 K, the right at 310 K (mean 305, variance 25, sigma 5). A segment across the middle
// reads half of each: mean 305, normalised 0; in sigmas from the mean they read -1 and +1, half
// in [-1, 0) and half in [1, 2).
TEST(SegmentFeatures, InfraredThroughTheRegistration) {
  core::SensorCalibration cam;
  cam.intrinsics = core::CameraIntrinsics::FromFov(40, 30, 40, 30);
  core::ThermalFrame frame;
  frame.temperature_K = core::ImageF(40, 30);
  frame.counts = core::ImageU16(40, 30);
  for (int y = 0; y < 30; ++y) {
    for (int x = 0; x < 40; ++x) frame.temperature_K.at(x, y) = x < 20 ? 300.f : 310.f;
  }
  const InfraredImage ir = InfraredImage::FromFrame(frame, cam, cam);
  EXPECT_NEAR(ir.mean, 305.0, 1e-9);
  EXPECT_NEAR(ir.variance, 25.0, 1e-9);
  // 20 points at 4 m spread symmetrically about the optical axis, pixels 10..29.
  core::ImageF p(20, 1, 3);
  for (int i = 0; i < 20; ++i) {
    core::Vec2 pixel(10 + i, 14.5);
    const core::Vec3 ray = cam.intrinsics.RayDirection(pixel);
    const core::Vec3 point = ray * (4.0 / ray.z());
    for (int c = 0; c < 3; ++c) p.at(i, 0, c) = static_cast<float>(point(c));
  }
  const RangeFeatureSet set = RangeFeatureSet::kShapeAndInfrared;
  const Eigen::VectorXd f = SegmentFeatures(p, WholeRow(20), set, &ir);
  const auto at = [&](const char* n) { return f(Index(n, set)); };
  EXPECT_NEAR(at("ir_mean"), 305.0, 1e-4);
  EXPECT_NEAR(at("ir_norm"), 0.0, 1e-6);
  EXPECT_NEAR(at("ir_hist_0"), 0.0, 1e-12);
  EXPECT_NEAR(at("ir_hist_1"), 0.5, 1e-12);
  EXPECT_NEAR(at("ir_hist_2"), 0.0, 1e-12);
  EXPECT_NEAR(at("ir_hist_3"), 0.5, 1e-12);
  EXPECT_NEAR(at("ir_coverage"), 1.0, 1e-12);
  // Moved 2 m to the left in the thermal camera's view, the points fall outside its image.
  InfraredImage away = ir;
  away.X_TC.translation() = core::Vec3(20.0, 0, 0);
  const Eigen::VectorXd g = SegmentFeatures(p, WholeRow(20), set, &away);
  EXPECT_EQ(g(Index("ir_coverage", set)), 0.0);
  EXPECT_EQ(g(Index("ir_mean", set)), 0.0);
  // The samples computed once for the frame give the same features bit for bit, and each is the
  // brightness at the pixel it projects to.
  const core::ImageF samples = InfraredSamples(p, ir);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(samples.at(i, 0), i < 10 ? 300.f : 310.f) << i;
  const Eigen::VectorXd from_samples = SegmentFeatures(p, WholeRow(20), set, &ir, samples);
  ASSERT_EQ(from_samples.size(), f.size());
  for (Eigen::Index k = 0; k < f.size(); ++k) EXPECT_EQ(from_samples(k), f(k)) << k;
  const core::ImageF outside = InfraredSamples(p, away);
  for (float b : outside.values()) EXPECT_TRUE(std::isnan(b));
}

}  // namespace
}  // namespace tofir::detector
