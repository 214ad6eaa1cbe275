#include "detector/range/flying_pixels.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

namespace tofir::detector {

namespace {

bool Valid(const core::ImageF& points_C, int x, int y) {
  return std::isfinite(points_C.at(x, y, 2));
}

// The variance at (x, y) over whichever of its neighbours are valid: the valid neighbours' z,
// then two passes, the mean, then the squared deviations (no cancellation at 10 m depths).
float PartialNeighbourhoodVariance(const core::ImageF& points_C, int x, int y) {
  const int w = points_C.width(), h = points_C.height();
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
  return static_cast<float>(squares / n);
}

// z and z / 9 of one pixel row, for the full neighbourhoods of the rows around it.
struct RowTerms {
  std::vector<double> z, ninth;
  std::vector<uint8_t> valid;
};

void FillRowTerms(const core::ImageF& points_C, int y, RowTerms* row) {
  const int w = points_C.width();
  row->z.resize(w);
  row->ninth.resize(w);
  row->valid.resize(w);
  for (int x = 0; x < w; ++x) {
    row->z[x] = points_C.at(x, y, 2);
    row->ninth[x] = row->z[x] / 9;
    row->valid[x] = std::isfinite(row->z[x]);
  }
}

// The variance of the nine z around each pixel 1..w-2 of the middle row into `out` (meaningless
// where a neighbour is invalid), with the operations of PartialNeighbourhoodVariance at n = 9 in
// the same order (so bit for bit its value) but with each z / 9 computed once per pixel instead of
// once per neighbourhood, in a loop over the row that vectorises.
void FullNeighbourhoodVariances(const std::array<const RowTerms*, 3>& rows,
                                std::vector<float>* out) {
  const int w = static_cast<int>(rows[1]->z.size());
  out->resize(w);
  const double *ninth0 = rows[0]->ninth.data(), *ninth1 = rows[1]->ninth.data(),
               *ninth2 = rows[2]->ninth.data();
  const double *z0 = rows[0]->z.data(), *z1 = rows[1]->z.data(), *z2 = rows[2]->z.data();
  float* variance = out->data();
  for (int x = 1; x + 1 < w; ++x) {
    double mean = 0;
    for (const double* ninth : {ninth0, ninth1, ninth2}) {
      for (int u = x - 1; u <= x + 1; ++u) mean += ninth[u];
    }
    double squares = 0;
    for (const double* z : {z0, z1, z2}) {
      for (int u = x - 1; u <= x + 1; ++u) squares += (z[u] - mean) * (z[u] - mean);
    }
    variance[x] = static_cast<float>(squares / 9);
  }
}

bool AllValid(const std::array<const RowTerms*, 3>& rows, int x) {
  for (const RowTerms* r : rows) {
    if (!r->valid[x - 1] || !r->valid[x] || !r->valid[x + 1]) return false;
  }
  return true;
}

}  // namespace

core::ImageF NeighbourhoodZVariance(const core::ImageF& points_C) {
  TOFIR_CHECK(points_C.channels() == 3);
  const int w = points_C.width(), h = points_C.height();
  core::ImageF variance(w, h, 1, std::numeric_limits<float>::quiet_NaN());
  // A ring of the three rows around y; the image's border pixels and the neighbourhoods with an
  // invalid pixel take the partial path.
  std::array<RowTerms, 3> ring;
  std::vector<float> full_variance;
  for (int y = 0; y < std::min(h, 2); ++y) FillRowTerms(points_C, y, &ring[y % 3]);
  for (int y = 0; y < h; ++y) {
    if (y + 1 < h && y >= 1) FillRowTerms(points_C, y + 1, &ring[(y + 1) % 3]);
    const bool interior_row = y >= 1 && y + 1 < h;
    const std::array<const RowTerms*, 3> rows = {&ring[(y + 2) % 3], &ring[y % 3],
                                                 &ring[(y + 1) % 3]};
    if (interior_row) FullNeighbourhoodVariances(rows, &full_variance);
    for (int x = 0; x < w; ++x) {
      if (!Valid(points_C, x, y)) continue;
      const bool full = interior_row && x >= 1 && x + 1 < w && AllValid(rows, x);
      variance.at(x, y) = full ? full_variance[x] : PartialNeighbourhoodVariance(points_C, x, y);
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
