// The temperature noise's per-box bounds (sensor_models/thermal/surface_temperature.h) against
// dense sampling of the noise: never exceeded, and far below the cell-independent worst case that
// the thermal camera's adaptive rule used before (docs/thermal.md).
#include "sensor_models/thermal/surface_temperature.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "core/math.h"

namespace tofir::sensors {
namespace {

using core::Vec3;

TEST(SurfaceTemperatureTest, NoiseBoundsHoldOverRandomBoxes) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> centre(-3, 3), unit(0, 1);
  std::normal_distribution<double> normal;
  const NoiseBounds worst = TemperatureNoiseBounds(Vec3::Zero(), Vec3::Constant(10), 1);
  double worst_curvature = 0;
  for (double c : worst.curvature_per_m2) worst_curvature += c;
  double curvature_share = 0, gradient_share = 0, tightest = 0;
  const int boxes = 400, points = 150;
  const double step = 2e-5;
  for (int b = 0; b < boxes; ++b) {
    const uint64_t key = 100 + b % 7;
    const Vec3 lo(centre(rng), centre(rng), centre(rng));
    // Footprint-sized boxes (up to 4 cm, flat ones too) and a few spanning several cells.
    const double size = b % 10 == 0 ? 0.4 : 0.04;
    const Vec3 hi = lo + size * Vec3(unit(rng), unit(rng), b % 3 == 0 ? 0.0 : unit(rng));
    const NoiseBounds bound = TemperatureNoiseBounds(lo, hi, key);
    double curvature = 0, range = 0;
    for (int o = 0; o < kTemperatureNoiseOctaves; ++o) {
      EXPECT_LE(bound.curvature_per_m2[o], worst.curvature_per_m2[o]);
      EXPECT_LE(bound.range[o], worst.range[o] + 1e-15);
      curvature += bound.curvature_per_m2[o];
      range += bound.range[o];
    }
    EXPECT_LE(bound.gradient_per_m, worst.gradient_per_m + 1e-12);
    if (size < 0.1) {
      curvature_share += curvature / worst_curvature / (boxes * 0.9);
      gradient_share += bound.gradient_per_m / worst.gradient_per_m / (boxes * 0.9);
    }
    double lo_n = 1, hi_n = -1;
    for (int k = 0; k < points; ++k) {
      Vec3 p;
      for (int a = 0; a < 3; ++a) p[a] = lo[a] + unit(rng) * (hi[a] - lo[a]);
      const double n = TemperatureNoise(p, key);
      lo_n = std::min(lo_n, n);
      hi_n = std::max(hi_n, n);
      // The second derivative along a random direction within the box's span (a flat box:
      // its plane), central differences.
      Vec3 d(normal(rng), normal(rng), normal(rng));
      Vec3 q = p;
      for (int a = 0; a < 3; ++a) {
        if (hi[a] - lo[a] > 2 * step) {
          q[a] = std::clamp(q[a], lo[a] + step, hi[a] - step);
        } else {
          d[a] = 0;
        }
      }
      d.normalize();
      const double second = (TemperatureNoise(q + step * d, key) - 2 * TemperatureNoise(q, key) +
                             TemperatureNoise(q - step * d, key)) /
                            (step * step);
      EXPECT_LE(std::abs(second), curvature + 0.5) << b << " " << k;
      tightest = std::max(tightest, std::abs(second) / curvature);
      Vec3 gradient;
      for (int a = 0; a < 3; ++a) {
        const Vec3 e = 1e-6 * Vec3::Unit(a);
        gradient[a] = (TemperatureNoise(q + e, key) - TemperatureNoise(q - e, key)) / 2e-6;
      }
      EXPECT_LE(gradient.norm(), bound.gradient_per_m * (1 + 1e-6) + 1e-6) << b << " " << k;
    }
    EXPECT_LE(hi_n - lo_n, range + 1e-12) << b;
  }
  std::printf(
      "noise bounds over footprint-sized boxes: curvature %.3f, gradient %.3f of the worst case "
      "on average; sampled curvature up to %.2f of its bound\n",
      curvature_share, gradient_share, tightest);
  EXPECT_LT(curvature_share, 0.5);
  EXPECT_LT(gradient_share, 0.7);
  EXPECT_GT(tightest, 0.2);  // not a vacuous bound
}

}  // namespace
}  // namespace tofir::sensors
