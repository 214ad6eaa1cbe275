#include "sensor_models/surface_temperature.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "core/rng.h"

namespace tofir::sensors {
namespace {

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

// The eight lattice values of one cell (x..x+1, y..y+1, z..z+1) of one key, [j][k][i] for
// (x + i, y + j, z + k). A thread keeps the last cell of each octave: neighbouring samples
// (a pixel's strata, a tile of corners) mostly fall into one cell, and a hit gives the very
// values a miss computes, so the noise is the same whatever the order of evaluation.
struct LatticeCell {
  bool valid = false;
  uint64_t key = 0;
  int64_t x = 0, y = 0, z = 0;
  double value[2][2][2] = {};
};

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
                               const std::array<uint64_t, kTemperatureNoiseOctaves>& keys) {
  static thread_local std::array<LatticeCell, kTemperatureNoiseOctaves> cells;
  double sum = 0, norm = 0, amplitude = 1, frequency = 1.0 / kTemperatureNoiseWavelength_m;
  for (int o = 0; o < kTemperatureNoiseOctaves; ++o) {
    sum += amplitude * ValueNoise(p_m * frequency, keys[o], &cells[o]);
    norm += amplitude;
    amplitude *= 0.5;
    frequency *= 2.0;
  }
  return sum / norm;
}

}  // namespace

double TemperatureNoise(const core::Vec3& p_m, uint64_t key) {
  return TemperatureNoiseOctaves(p_m, OctaveKeys(key));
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

double SurfaceTemperatures::At_K(int material, const core::Vec3& p_object_m) const {
  const double v = variation_K_[material];
  if (v == 0) return base_K_[material];
  return base_K_[material] + v * TemperatureNoiseOctaves(p_object_m, key_[material]);
}

}  // namespace tofir::sensors
