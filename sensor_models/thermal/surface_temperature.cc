#include "sensor_models/thermal/surface_temperature.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>

#include "core/rng.h"

namespace tofir::sensors {
namespace {

using core::Vec3;

constexpr double kZeroC_K = 273.15;
// Skin model: 33 C at <= 15 C air, 34 C at >= 30 C air, linear between.
constexpr double kSkinCold_C = 33.0, kSkinWarm_C = 34.0;
constexpr double kAirCold_C = 15.0, kAirWarm_C = 30.0;

// Uniform in [-1, 1] at an integer lattice point: one SplitMix64 round of the point hashed with
// large odd multipliers (cheap enough for every ray).
double Lattice(uint64_t key, int64_t x, int64_t y, int64_t z) {
  const uint64_t h = core::Mix64(key ^ (static_cast<uint64_t>(x) * 0x9e3779b97f4a7c15ull) ^
                                 (static_cast<uint64_t>(y) * 0xc2b2ae3d27d4eb4full) ^
                                 (static_cast<uint64_t>(z) * 0x165667b19e3779f9ull));
  return static_cast<double>(h >> 11) * 0x1.0p-52 - 1.0;
}

// Quintic fade 6t^5 - 15t^4 + 10t^3 (C2-continuous value noise, Perlin 2002).
double Fade(double t) { return t * t * t * (t * (t * 6 - 15) + 10); }

using LatticeCell = TemperatureNoiseCache::LatticeCell;
using CellSummary = TemperatureNoiseCache::CellSummary;
using CellSummaries = TemperatureNoiseCache::CellSummaries;
constexpr int kCellSummarySlots = TemperatureNoiseCache::kCellSummarySlots;

const LatticeCell& CellAt(LatticeCell* cell, uint64_t key, int64_t x, int64_t y, int64_t z) {
  if (!cell->valid || cell->x != x || cell->y != y || cell->z != z || cell->key != key) {
    cell->valid = true;
    cell->key = key;
    cell->x = x;
    cell->y = y;
    cell->z = z;
    for (int j = 0; j < 2; ++j) {
      for (int k = 0; k < 2; ++k) {
        for (int i = 0; i < 2; ++i) cell->value[j][k][i] = Lattice(key, x + i, y + j, z + k);
      }
    }
  }
  return *cell;
}

// Trilinear value noise in [-1, 1] at p (lattice units); `cell` caches the lattice values.
double ValueNoise(const core::Vec3& p, uint64_t key, LatticeCell* cell) {
  const double fx = std::floor(p.x()), fy = std::floor(p.y()), fz = std::floor(p.z());
  const int64_t x = static_cast<int64_t>(fx), y = static_cast<int64_t>(fy),
                z = static_cast<int64_t>(fz);
  const double u = Fade(p.x() - fx), v = Fade(p.y() - fy), w = Fade(p.z() - fz);
  const LatticeCell& lattice = CellAt(cell, key, x, y, z);
  double c[2][2];
  for (int j = 0; j < 2; ++j) {
    for (int k = 0; k < 2; ++k) {
      const double a = lattice.value[j][k][0], b = lattice.value[j][k][1];
      c[j][k] = a + u * (b - a);
    }
  }
  const double c0 = c[0][0] + v * (c[1][0] - c[0][0]);
  const double c1 = c[0][1] + v * (c[1][1] - c[0][1]);
  return c0 + w * (c1 - c0);
}

}  // namespace

double SkinTemperature_K(double air_K) {
  const double s =
      std::clamp((air_K - kZeroC_K - kAirCold_C) / (kAirWarm_C - kAirCold_C), 0.0, 1.0);
  return kZeroC_K + kSkinCold_C + s * (kSkinWarm_C - kSkinCold_C);
}

double ClothingTemperature_K(double skin_K, double air_K, double insulation) {
  return skin_K + insulation * (air_K - skin_K);
}

double BaseTemperature_K(const scenes::Material& m, double air_K, double rock_K) {
  switch (m.temperature_source) {
    case scenes::TemperatureSource::kFixed:
      return m.temperature_K;
    case scenes::TemperatureSource::kAir:
      return air_K + m.offset_K;
    case scenes::TemperatureSource::kRock:
      return rock_K + m.offset_K;
    case scenes::TemperatureSource::kSkin:
      return SkinTemperature_K(air_K) + m.offset_K;
    case scenes::TemperatureSource::kClothing:
      return ClothingTemperature_K(SkinTemperature_K(air_K), air_K, m.insulation) + m.offset_K;
  }
  return air_K;
}

namespace {

// The lattice key of each octave of TemperatureNoise(p, key).
std::array<uint64_t, kTemperatureNoiseOctaves> OctaveKeys(uint64_t key) {
  std::array<uint64_t, kTemperatureNoiseOctaves> keys;
  for (int o = 0; o < kTemperatureNoiseOctaves; ++o) {
    keys[o] = core::Mix64(key + static_cast<uint64_t>(o));
  }
  return keys;
}

double TemperatureNoiseOctaves(const core::Vec3& p_m,
                               const std::array<uint64_t, kTemperatureNoiseOctaves>& keys,
                               std::array<LatticeCell, kTemperatureNoiseOctaves>* cells) {
  double sum = 0, norm = 0, amplitude = 1, frequency = 1.0 / kTemperatureNoiseWavelength_m;
  for (int o = 0; o < kTemperatureNoiseOctaves; ++o) {
    sum += amplitude * ValueNoise(p_m * frequency, keys[o], &(*cells)[o]);
    norm += amplitude;
    amplitude *= 0.5;
    frequency *= 2.0;
  }
  return sum / norm;
}

// The quintic fade's slope F'(t) = 30 t^2 (1 - t)^2 (largest 15/8 at t = 1/2) and curvature
// F''(t) = 60 t (2t - 1)(t - 1) (extremes +-10/sqrt(3) at t = 1/2 -+ sqrt(3)/6), and their
// largest magnitudes over [a, b] within [0, 1].
double FadeSlope(double t) { return 30 * t * t * (1 - t) * (1 - t); }
double FadeCurvature(double t) { return 60 * t * (2 * t - 1) * (t - 1); }
double MaxFadeSlope(double a, double b) { return FadeSlope(std::clamp(0.5, a, b)); }
double MaxFadeCurvature(double a, double b) {
  double m = std::max(std::abs(FadeCurvature(a)), std::abs(FadeCurvature(b)));
  for (double t : {0.5 - 0.28867513459481287, 0.5 + 0.28867513459481287}) {
    if (a <= t && t <= b) m = std::max(m, std::abs(FadeCurvature(t)));
  }
  return m;
}

// One octave's bounds in lattice units. The worst case of any cell (docs/thermal.md): |second
// derivative| 36 (the constant the adaptive rule has always used; sampled worst cases stay
// below 15), range 2, slope sqrt(3) * 2 * 15/8.
struct OctaveBounds {
  double curvature = 36, range = 2, gradient = 1.7320508075688772 * 3.75;
};

const CellSummary& SummaryAt(CellSummaries* cache, uint64_t key, int64_t x, int64_t y, int64_t z) {
  const uint64_t slot =
      (static_cast<uint64_t>(x) * 73856093u ^ static_cast<uint64_t>(y) * 19349663u ^
       static_cast<uint64_t>(z) * 83492791u) %
      kCellSummarySlots;
  CellSummary& c = (*cache)[slot];
  if (c.valid && c.x == x && c.y == y && c.z == z && c.key == key) return c;
  c = CellSummary{true, key, x, y, z};
  double v[2][2][2];  // [i][j][k] at (x + i, y + j, z + k)
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      for (int k = 0; k < 2; ++k) v[i][j][k] = Lattice(key, x + i, y + j, z + k);
    }
  }
  c.lo = c.hi = v[0][0][0];
  for (int p = 0; p < 2; ++p) {
    for (int q = 0; q < 2; ++q) {
      c.d[0] = std::max(c.d[0], std::abs(v[1][p][q] - v[0][p][q]));
      c.d[1] = std::max(c.d[1], std::abs(v[p][1][q] - v[p][0][q]));
      c.d[2] = std::max(c.d[2], std::abs(v[p][q][1] - v[p][q][0]));
      for (int r = 0; r < 2; ++r) {
        c.lo = std::min(c.lo, v[p][q][r]);
        c.hi = std::max(c.hi, v[p][q][r]);
      }
    }
    c.mixed[0] = std::max(c.mixed[0], std::abs(v[1][1][p] - v[1][0][p] - v[0][1][p] + v[0][0][p]));
    c.mixed[1] = std::max(c.mixed[1], std::abs(v[1][p][1] - v[1][p][0] - v[0][p][1] + v[0][p][0]));
    c.mixed[2] = std::max(c.mixed[2], std::abs(v[p][1][1] - v[p][1][0] - v[p][0][1] + v[p][0][0]));
  }
  return c;
}

// The bounds of one octave's value noise over the box [lo, hi] (lattice units) from the values
// of the cells it touches. In a cell, with t the fractional coordinates and B_0 = 1 - F,
// B_1 = F, d2n/dt_a2 = F''(t_a) * (a convex blend of the 4 differences along a) and
// d2n/dt_a dt_b = F'(t_a) F'(t_b) * (a blend of the 2 mixed differences of the a-b faces), so
// |H_ab| <= M_ab from the largest F', |F''| over the box's part of the cell and the largest
// differences; |d.H.d| <= |d|.M.|d| <= lambda_max(M) <= max_i (M x)_i / x_i for any x > 0
// (Collatz-Wielandt; x = M 1). The gradient's axis a is F'(t_a) times a blend of differences;
// the noise is a convex blend of the cell's values (range).
OctaveBounds OctaveBoundsIn(const Vec3& lo, const Vec3& hi, uint64_t key, CellSummaries* cache) {
  const Vec3 first = lo.array().floor().matrix(), last = hi.array().floor().matrix();
  if ((last - first).maxCoeff() > 1) return OctaveBounds{};
  OctaveBounds b{0, 0, 0};
  double vmin = 1, vmax = -1;
  for (double cz = first.z(); cz <= last.z(); ++cz) {
    for (double cy = first.y(); cy <= last.y(); ++cy) {
      for (double cx = first.x(); cx <= last.x(); ++cx) {
        const Vec3 cell(cx, cy, cz);
        const CellSummary& c = SummaryAt(cache, key, static_cast<int64_t>(cx),
                                         static_cast<int64_t>(cy), static_cast<int64_t>(cz));
        vmin = std::min(vmin, c.lo);
        vmax = std::max(vmax, c.hi);
        double slope[3], curvature[3];
        for (int a = 0; a < 3; ++a) {
          const double t0 = std::max(0.0, lo[a] - cell[a]), t1 = std::min(1.0, hi[a] - cell[a]);
          slope[a] = MaxFadeSlope(t0, t1);
          curvature[a] = MaxFadeCurvature(t0, t1);
        }
        const double xy = slope[0] * slope[1] * c.mixed[0], xz = slope[0] * slope[2] * c.mixed[1],
                     yz = slope[1] * slope[2] * c.mixed[2];
        const double M[3][3] = {{curvature[0] * c.d[0], xy, xz},
                                {xy, curvature[1] * c.d[1], yz},
                                {xz, yz, curvature[2] * c.d[2]}};
        double x[3], largest = 0;
        for (int i = 0; i < 3; ++i) largest = std::max(largest, x[i] = M[i][0] + M[i][1] + M[i][2]);
        double lambda = 0;
        for (int i = 0; largest > 0 && i < 3; ++i) x[i] += 1e-9 * largest;
        for (int i = 0; largest > 0 && i < 3; ++i) {
          lambda = std::max(lambda, (M[i][0] * x[0] + M[i][1] * x[1] + M[i][2] * x[2]) / x[i]);
        }
        b.curvature = std::max(b.curvature, lambda);
        b.gradient = std::max(b.gradient,
                              std::hypot(slope[0] * c.d[0], slope[1] * c.d[1], slope[2] * c.d[2]));
      }
    }
  }
  b.range = vmax - vmin;
  b.curvature = std::min(b.curvature, OctaveBounds{}.curvature);
  return b;
}

// The bounds of the normalised sum from each octave's (lattice units) bound_of(o, frequency).
template <typename OctaveBoundsOf>
NoiseBounds WeightedNoiseBounds(const OctaveBoundsOf& bound_of) {
  NoiseBounds bounds;
  double norm = 0, amplitude = 1;
  for (int o = 0; o < kTemperatureNoiseOctaves; ++o, amplitude *= 0.5) norm += amplitude;
  amplitude = 1;
  double frequency = 1.0 / kTemperatureNoiseWavelength_m;
  for (int o = 0; o < kTemperatureNoiseOctaves; ++o) {
    const OctaveBounds b = bound_of(o, frequency);
    const double w = amplitude / norm;
    bounds.curvature_per_m2[o] = w * b.curvature * frequency * frequency;
    bounds.range[o] = w * b.range;
    bounds.gradient_per_m += w * b.gradient * frequency;
    amplitude *= 0.5;
    frequency *= 2.0;
  }
  return bounds;
}

NoiseBounds TemperatureNoiseBoundsOctaves(
    const core::Vec3& lo_m, const core::Vec3& hi_m,
    const std::array<uint64_t, kTemperatureNoiseOctaves>& keys,
    std::array<CellSummaries, kTemperatureNoiseOctaves>* summaries) {
  return WeightedNoiseBounds([&](int o, double frequency) {
    return OctaveBoundsIn(lo_m * frequency, hi_m * frequency, keys[o], &(*summaries)[o]);
  });
}

}  // namespace

double TemperatureNoise(const core::Vec3& p_m, uint64_t key) {
  std::array<LatticeCell, kTemperatureNoiseOctaves> cells;
  return TemperatureNoiseOctaves(p_m, OctaveKeys(key), &cells);
}

NoiseBounds TemperatureNoiseBounds(const core::Vec3& lo_m, const core::Vec3& hi_m, uint64_t key) {
  const auto summaries = std::make_unique<std::array<CellSummaries, kTemperatureNoiseOctaves>>();
  return TemperatureNoiseBoundsOctaves(lo_m, hi_m, OctaveKeys(key), summaries.get());
}

NoiseBounds WorstTemperatureNoiseBounds() {
  return WeightedNoiseBounds([](int, double) { return OctaveBounds{}; });
}

SurfaceTemperatures::SurfaceTemperatures(const scenes::World& world) {
  const int n = world.materials.size();
  base_K_.resize(n);
  variation_K_.resize(n);
  key_.resize(n);
  for (int i = 0; i < n; ++i) {
    const scenes::Material& m = world.materials[i];
    base_K_[i] = BaseTemperature_K(m, world.air_temperature_K, world.rock_temperature_K);
    variation_K_[i] = m.variation_K;
    key_[i] = OctaveKeys(core::HashKey({world.seed, static_cast<uint64_t>(core::Stream::kWorld),
                                        0x7468726dull, static_cast<uint64_t>(i)}));
  }
}

double SurfaceTemperatures::At_K(int material, const core::Vec3& p_object_m,
                                 TemperatureNoiseCache* cache) const {
  const double v = variation_K_[material];
  if (v == 0) return base_K_[material];
  return base_K_[material] + v * TemperatureNoiseOctaves(p_object_m, key_[material], &cache->cells);
}

NoiseBounds SurfaceTemperatures::NoiseBoundsIn(int material, const core::Vec3& lo_m,
                                               const core::Vec3& hi_m,
                                               TemperatureNoiseCache* cache) const {
  return TemperatureNoiseBoundsOctaves(lo_m, hi_m, key_[material], &cache->summaries);
}

}  // namespace tofir::sensors
