// The flying-pixel filter against hand-computed 3x3 variances: a step edge with a mixed column,
// a tilted plane and invalid pixels.
#include "detector/range/flying_pixels.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

namespace tofir::detector {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// W x H points at z(x, y) (x, y of the points are the pixel indices in cm: unused by the filter).
template <class Z>
core::ImageF Points(int w, int h, Z z) {
  core::ImageF p(w, h, 3);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      p.at(x, y, 0) = 0.01f * x;
      p.at(x, y, 1) = 0.01f * y;
      p.at(x, y, 2) = z(x, y);
    }
  }
  return p;
}

// A wall at 3 m, one column of mixed pixels at 4 m, a wall at 5 m: at the mixed column the nine
// z are three each of 3, 4, 5 (variance 2/3 m²); beside it six of 3 and three of 4 (variance
// 2/9); three columns are flying, the rest kept.
TEST(FlyingPixels, StepEdgeWithAMixedColumn) {
  const core::ImageF p = Points(20, 5, [](int x, int) {
    return x < 10 ? 3.f : x == 10 ? 4.f : 5.f;
  });
  const core::ImageF var = NeighbourhoodZVariance(p);
  EXPECT_NEAR(var.at(10, 2), 2.0 / 3.0, 1e-6);
  EXPECT_NEAR(var.at(9, 2), 2.0 / 9.0, 1e-6);
  EXPECT_NEAR(var.at(11, 2), 2.0 / 9.0, 1e-6);
  EXPECT_EQ(var.at(5, 2), 0.0f);
  // At the image's corner only the 4 valid neighbours count.
  EXPECT_EQ(var.at(0, 0), 0.0f);
  const core::ImageU8 kept = KeptPixels(p, FlyingPixelConfig{});
  for (int y = 0; y < 5; ++y) {
    for (int x = 0; x < 20; ++x) EXPECT_EQ(kept.at(x, y), x >= 9 && x <= 11 ? 0 : 1) << x;
  }
}

// A plane tilted 1 cm per pixel: the nine z are z0 - 1, z0, z0 + 1 cm three times each,
// variance 2/3 cm², far below the default (10 cm)²; kept.
TEST(FlyingPixels, TiltedPlaneIsKept) {
  const core::ImageF p = Points(8, 8, [](int x, int) { return 2.f + 0.01f * x; });
  EXPECT_NEAR(NeighbourhoodZVariance(p).at(4, 4), 2.0 / 3.0 * 1e-4, 1e-8);
  const core::ImageU8 kept = KeptPixels(p, FlyingPixelConfig{});
  for (uint8_t k : kept.values()) EXPECT_EQ(k, 1);
}

// An invalid pixel is never kept and does not count in its neighbours' variance.
TEST(FlyingPixels, InvalidPixelsAreDroppedAndIgnored) {
  core::ImageF p = Points(6, 6, [](int, int) { return 3.f; });
  p.at(2, 2, 0) = p.at(2, 2, 1) = p.at(2, 2, 2) = kNaN;
  const core::ImageF var = NeighbourhoodZVariance(p);
  EXPECT_TRUE(std::isnan(var.at(2, 2)));
  EXPECT_EQ(var.at(3, 3), 0.0f);
  const core::ImageU8 kept = KeptPixels(p, FlyingPixelConfig{});
  EXPECT_EQ(kept.at(2, 2), 0);
  EXPECT_EQ(kept.at(3, 3), 1);
}

// The variance as the filter's definition reads, per pixel: the valid neighbours' z, their mean
// (each z / n summed in row-major order), then the mean squared deviation.
float ReferenceVariance(const core::ImageF& p, int x, int y) {
  std::vector<double> z;
  for (int v = y - 1; v <= y + 1; ++v) {
    for (int u = x - 1; u <= x + 1; ++u) {
      if (u >= 0 && v >= 0 && u < p.width() && v < p.height() && std::isfinite(p.at(u, v, 2))) {
        z.push_back(p.at(u, v, 2));
      }
    }
  }
  double mean = 0;
  for (double d : z) mean += d / static_cast<double>(z.size());
  double squares = 0;
  for (double d : z) squares += (d - mean) * (d - mean);
  return static_cast<float>(squares / static_cast<double>(z.size()));
}

// The filter computes full neighbourhoods (one z / 9 per pixel) apart from partial ones (edges,
// invalid neighbours); on noisy depths with 10 % holes every pixel matches the definition bit
// for bit, so the thresholds chosen on validation data keep their meaning.
TEST(FlyingPixels, MatchesTheDefinitionBitForBit) {
  std::mt19937 rng(3);
  std::normal_distribution<float> noise(0.f, 0.05f);
  std::uniform_real_distribution<float> uniform(0.f, 1.f);
  core::ImageF p =
      Points(37, 23, [&](int x, int y) { return 2.f + 0.1f * x + 0.05f * y + noise(rng); });
  for (int y = 0; y < p.height(); ++y) {
    for (int x = 0; x < p.width(); ++x) {
      if (uniform(rng) < 0.1f) p.at(x, y, 2) = kNaN;
    }
  }
  const core::ImageF var = NeighbourhoodZVariance(p);
  for (int y = 0; y < p.height(); ++y) {
    for (int x = 0; x < p.width(); ++x) {
      if (!std::isfinite(p.at(x, y, 2))) {
        EXPECT_TRUE(std::isnan(var.at(x, y)));
        continue;
      }
      const float want = ReferenceVariance(p, x, y), got = var.at(x, y);
      EXPECT_EQ(std::memcmp(&want, &got, sizeof(float)), 0) << x << ", " << y;
    }
  }
}

}  // namespace
}  // namespace tofir::detector
