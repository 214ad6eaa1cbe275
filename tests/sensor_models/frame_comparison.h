// Comparisons of an adaptive frame with its brute-force reference, shared by the per-sensor
// tests and the parameterised sensor suite (tests/sensor_models/sensor_test.cc), so that both
// hold a camera to the same tolerance.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "core/math.h"
#include "core/thermal_frame.h"
#include "core/tof_frame.h"

namespace tofir::testing {

// An adaptive ToF frame against its brute-force reference, within the noise: at every pixel both
// are valid or both invalid, and valid distances agree within max(1 mm, sigma_d / 4), sigma_d =
// c / (4 sqrt2 pi f) sqrt(B) / A from the adaptive frame's electrons (30 MHz); with `amplitude`,
// amplitudes within sigma_A / 4, sigma_A = sqrt((B + s_r^2) / 2) (s_r = 50 e-). Pixels whose
// SNR lies within 5 % of min_snr are skipped: validity may differ only there (min_snr = 0 skips
// none).
struct NoiseComparison {
  int compared = 0;    // valid pixels compared
  double worst_d = 0;  // max |dd| / sigma_d
  double worst_a = 0;  // max |dA| / sigma_A (with `amplitude`)
};
inline void CompareWithinNoise(const core::ToFFrame& a, const core::ToFFrame& b, double min_snr,
                               bool amplitude, NoiseComparison* out) {
  const double sigma_k = core::kSpeedOfLight_mps / (4 * std::sqrt(2.0) * core::kPi * 30e6);
  for (int v = 0; v < a.height(); ++v) {
    for (int u = 0; u < a.width(); ++u) {
      const double A = a.amplitude_e.at(u, v), B = a.offset_e.at(u, v);
      const double snr = std::sqrt(2.0) * A / std::sqrt(B + 50.0 * 50.0);
      if (min_snr > 0 && std::abs(snr / min_snr - 1) < 0.05) continue;
      const double da = a.distance_m.at(u, v), db = b.distance_m.at(u, v);
      ASSERT_EQ(std::isfinite(da), std::isfinite(db)) << u << "," << v;
      if (!std::isfinite(da)) continue;
      const double sigma = sigma_k * std::sqrt(B) / A;
      EXPECT_NEAR(da, db, std::max(1e-3, 0.25 * sigma)) << u << "," << v;
      out->worst_d = std::max(out->worst_d, std::abs(da - db) / sigma);
      if (amplitude) {
        const double sigma_a = std::sqrt((B + 50.0 * 50.0) / 2);
        EXPECT_NEAR(A, b.amplitude_e.at(u, v), 0.25 * sigma_a) << u << "," << v;
        out->worst_a = std::max(out->worst_a, std::abs(A - b.amplitude_e.at(u, v)) / sigma_a);
      }
      ++out->compared;
    }
  }
}

// Largest and mean |T_a - T_b| over two thermal frames of one size, K.
struct TemperatureDifference {
  double max_K = 0, mean_K = 0;
};
inline TemperatureDifference Compare(const core::ThermalFrame& a, const core::ThermalFrame& b) {
  TemperatureDifference d;
  const std::size_t n = a.temperature_K.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double e = std::abs(a.temperature_K.data()[i] - b.temperature_K.data()[i]);
    d.max_K = std::max(d.max_K, e);
    d.mean_K += e / static_cast<double>(n);
  }
  return d;
}

}  // namespace tofir::testing
