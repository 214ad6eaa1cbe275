#include "detector/range/flying_pixels.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tofir::detector {

namespace {

bool Valid(const core::ImageF& points_C, int x, int y) {
  return std::isfinite(points_C.at(x, y, 2));
}

}  // namespace

core::ImageF NeighbourhoodZVariance(const core::ImageF& points_C) {
  TOFIR_CHECK(points_C.channels() == 3);
  const int w = points_C.width(), h = points_C.height();
  core::ImageF variance(w, h, 1, std::numeric_limits<float>::quiet_NaN());
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (!Valid(points_C, x, y)) continue;
      // The valid neighbours' z, then two passes: the mean, then the squared deviations (no
      // cancellation at 10 m depths).
      double z[9];
      int n = 0;
      for (int v = std::max(0, y - 1); v <= std::min(h - 1, y + 1); ++v) {
        for (int u = std::max(0, x - 1); u <= std::min(w - 1, x + 1); ++u) {
          if (Valid(points_C, u, v)) z[n++] = points_C.at(u, v, 2);
        }
      }
      double mean = 0;
      for (int i = 0; i < n; ++i) mean += z[i] / n;
      double squares = 0;
      for (int i = 0; i < n; ++i) squares += (z[i] - mean) * (z[i] - mean);
      variance.at(x, y) = static_cast<float>(squares / n);
    }
  }
  return variance;
}

core::ImageU8 KeptPixels(const core::ImageF& points_C, const FlyingPixelConfig& config) {
  const core::ImageF variance = NeighbourhoodZVariance(points_C);
  core::ImageU8 kept(points_C.width(), points_C.height(), 1, 0);
  for (std::size_t i = 0; i < kept.size(); ++i) {
    const float v = variance.values()[i];
    kept.values()[i] = std::isfinite(v) && v <= config.max_z_variance_m2 ? 1 : 0;
  }
  return kept;
}

}  // namespace tofir::detector
