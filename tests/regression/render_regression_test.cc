// The statistical regression tier (tests/README.md): the ToF distance and amplitude and the
// thermal temperature of a fixed analytic scene, kCandidateSamples fresh noise realisations per
// image, against the stored statistics of kReferenceSamples others (tests/data/reference/), by a
// per-pixel Welch t-test with a Sidak correction over the pixels at an overall alpha of 0.01.
// Where it fails it writes <build>/test_tmp/regression/<image>_error.png (red: rejected pixels).
//
// Regenerate the references after an intended change of a renderer's output statistics:
//   cmake --build build --target tofir_make_references
//   build/tests/tofir_make_references tests/data/reference
#include "tests/regression/render_statistics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "core/error.h"
#include "tests/test_util.h"

namespace tofir::testing {
namespace {

// The overall false-alarm probability of one image's test: the renderers are deterministic, so a
// passing test passes every time; alpha sizes how unlikely the stored pass was to be luck.
constexpr double kAlpha = 0.01;

std::string ReferencePath(const std::string& name) {
  return std::string(TOFIR_SOURCE_DIR) + "/tests/data/reference/" + name + ".stats";
}

// Compares a candidate with the stored reference of `name`; writes the error image on rejection.
WelchComparison CompareWithReference(const std::string& name, const PixelStatistics& candidate,
                                     bool write_error_image) {
  const PixelStatistics reference = ReadStatistics(ReferencePath(name));
  WelchComparison c = CompareWelch(reference, candidate, kAlpha);
  if (c.rejected_count > 0 && write_error_image) {
    const std::filesystem::path dir =
        std::filesystem::path(TOFIR_TEST_BINARY_DIR) / "test_tmp" / "regression";
    std::filesystem::create_directories(dir);
    WriteErrorImage((dir / (name + "_error.png")).string(), c);
  }
  return c;
}

// Every image of a sensor passes against its reference.
void ExpectMatchesReferences(const std::map<std::string, PixelStatistics>& candidate) {
  for (const auto& [name, stats] : candidate) {
    SCOPED_TRACE(name);
    const WelchComparison c = CompareWithReference(name, stats, true);
    EXPECT_EQ(c.rejected_count, 0)
        << c.rejected_count << " of " << c.t.size() << " pixels rejected (smallest p " << c.min_p
        << ", pixel alpha " << c.pixel_alpha << "); see " << TOFIR_TEST_BINARY_DIR
        << "/test_tmp/regression/" << name << "_error.png";
  }
}

// A change of the renderer that shifts every realisation by `offset` and scales it by `gain`
// moves means to gain m + offset and variances to gain^2 v; the tier must reject it.
void ExpectRejectsChange(const std::string& name, const PixelStatistics& candidate, float gain,
                         float offset) {
  PixelStatistics changed = candidate;
  for (std::size_t i = 0; i < changed.mean.size(); ++i) {
    changed.mean[i] = gain * changed.mean[i] + offset;
    changed.variance[i] *= gain * gain;
  }
  const WelchComparison c = CompareWithReference(name, changed, false);
  EXPECT_GT(c.rejected_count, 0) << name << " x " << gain << " + " << offset << " passed";
  // Its error image is red exactly at the rejected pixels.
  const std::string path = (TempDir("regression_" + name) / "error.png").string();
  WriteErrorImage(path, c);
  const cv::Mat image = cv::imread(path, cv::IMREAD_COLOR);
  ASSERT_EQ(image.cols, c.width);
  ASSERT_EQ(image.rows, c.height);
  int red = 0;
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) red += image.at<cv::Vec3b>(y, x) == cv::Vec3b(0, 0, 255);
  }
  EXPECT_EQ(red, c.rejected_count);
}

// One test per sensor, so that each renders its candidate once (tests run as processes of
// their own under ctest).
TEST(RenderRegression, ToFMatchesReferencesAndCatchesAGainAndAnOffset) {
  const auto candidate = RenderStatistics("tof", kCandidateFirstSeed, kCandidateSamples);
  ASSERT_EQ(candidate.size(), 2u);
  ExpectMatchesReferences(candidate);
  // A 1 % amplitude gain is rejected at 18 % of the pixels (those where the amplitude noise is
  // lowest), a 5 mm distance offset at 4 % (the ToF noise is 3 to 130 mm per realisation).
  ExpectRejectsChange("tof_amplitude_e", candidate.at("tof_amplitude_e"), 1.01f, 0);
  ExpectRejectsChange("tof_distance_m", candidate.at("tof_distance_m"), 1, 0.005f);
}

TEST(RenderRegression, ThermalMatchesReferenceAndCatchesA100MilliKelvinOffset) {
  const auto candidate = RenderStatistics("thermal", kCandidateFirstSeed, kCandidateSamples);
  ASSERT_EQ(candidate.size(), 1u);
  ExpectMatchesReferences(candidate);
  // 0.1 K, twice the NETD, is rejected at 85 % of the pixels.
  ExpectRejectsChange("thermal_temperature_K", candidate.at("thermal_temperature_K"), 1, 0.1f);
}

// Student's t against closed forms: Cauchy (1 dof), 2 dof, and the normal limit.
TEST(StudentT, TwoSidedPValueMatchesClosedForms) {
  const double kPi = 3.14159265358979323846;
  for (double t : {0.0, 0.3, 1.0, 2.5, 10.0, -4.0}) {
    SCOPED_TRACE(t);
    // 1 dof: p = 1 - 2 atan|t| / pi. 2 dof: p = 1 - |t| / sqrt(t^2 + 2). Both to 1e-12: the
    // continued fraction converges to 1e-15 relative.
    EXPECT_NEAR(StudentTwoSidedP(t, 1), 1 - 2 * std::atan(std::abs(t)) / kPi, 1e-12);
    EXPECT_NEAR(StudentTwoSidedP(t, 2), 1 - std::abs(t) / std::sqrt(t * t + 2), 1e-12);
    // 1e7 dof: the normal erfc(|t| / sqrt 2), to the O(1 / dof) difference of the two laws.
    EXPECT_NEAR(StudentTwoSidedP(t, 1e7), std::erfc(std::abs(t) / std::sqrt(2.0)), 1e-6);
  }
  EXPECT_EQ(StudentTwoSidedP(INFINITY, 5), 0);
}

// Welch's statistic, its Sidak threshold and the zero-variance rule on hand-made statistics.
TEST(Welch, StatisticThresholdAndZeroVariance) {
  PixelStatistics a{3, 1, 10, {1.0f, 2.0f, 5.0f}, {0.4f, 0.0f, 0.0f}};
  PixelStatistics b{3, 1, 5, {1.6f, 2.0f, 5.5f}, {0.5f, 0.0f, 0.0f}};
  const WelchComparison c = CompareWelch(a, b, 0.01);
  // t = (1 - 1.6) / sqrt(0.4 / 10 + 0.5 / 5) = -0.6 / sqrt(0.14).
  EXPECT_NEAR(c.t[0], -0.6 / std::sqrt(0.14), 1e-6);
  EXPECT_EQ(c.rejected[0], 0);
  EXPECT_NEAR(c.pixel_alpha, 1 - std::pow(0.99, 1.0 / 3), 1e-15);
  EXPECT_EQ(c.rejected[1], 0);  // equal constants
  EXPECT_EQ(c.rejected[2], 1);  // different constants
  EXPECT_EQ(c.rejected_count, 1);
}

TEST(Statistics, FileRoundTripAndErrors) {
  const std::filesystem::path dir = TempDir("render_statistics");
  PixelStatistics s{2, 1, 4, {1.5f, -2.25f}, {0.125f, 3.0f}};
  WriteStatistics((dir / "a.stats").string(), s);
  const PixelStatistics r = ReadStatistics((dir / "a.stats").string());
  EXPECT_EQ(r.width, 2);
  EXPECT_EQ(r.height, 1);
  EXPECT_EQ(r.samples, 4);
  EXPECT_EQ(r.mean, s.mean);
  EXPECT_EQ(r.variance, s.variance);
  try {
    ReadStatistics((dir / "missing.stats").string());
    FAIL() << "no error";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("missing.stats"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tofir::testing
