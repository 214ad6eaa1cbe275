// Surface temperatures for the thermal camera (docs/thermal.md; references: docs/references.md):
// the base temperature of each material from its temperature model, plus deterministic spatial
// variation.
//
//   source    base temperature                                 source of the model
//   fixed     Material::temperature_K                          material library
//   air       World::air_temperature_K + offset_K              surfaces in equilibrium with air
//   rock      World::rock_temperature_K + offset_K             virgin rock / ventilated walls
//   skin      T_skin(T_air) + offset_K, see SkinTemperature_K  exposed skin 33-34 C (references)
//   clothing  T_skin + insulation (T_air - T_skin) + offset_K  0 = at skin, 1 = at air temperature
//
// Spatial variation: T = base + variation_K * n(p), with n in [-1, 1] a fractal value noise of
// the position p in the object's own frame (world frame for static geometry, the part frame for
// actor parts, so a person's pattern moves with the person): three octaves of trilinear value
// noise with quintic fade, wavelengths 0.5, 0.25 and 0.125 m, amplitudes 1, 1/2, 1/4,
// normalised by their sum (so |n| <= 1 and variation_K is the largest deviation). Lattice values
// are uniform in [-1, 1] from a hash of (world seed, material id, octave, lattice point): the
// same world gives the same pattern on every run and thread.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "core/math.h"
#include "scenes/world/material.h"
#include "scenes/world/world.h"

namespace tofir::sensors {

// Exposed-skin surface temperature, K: 33.0 C at air temperatures of 15 C and below, rising
// linearly to 34.0 C at 30 C and above (skin stays at 33-34 C, docs/references.md; the weak rise
// with air temperature follows the smaller heat loss of warm surroundings).
double SkinTemperature_K(double air_K);
// Clothing surface between skin and air: T_skin + insulation (T_air - T_skin), K.
double ClothingTemperature_K(double skin_K, double air_K, double insulation);
// Base temperature of a material (before spatial variation) in a world with these air and rock
// temperatures, K.
double BaseTemperature_K(const scenes::Material& m, double air_K, double rock_K);

// The noise's first (coarsest) wavelength and its octaves: the finest wavelength is
// kTemperatureNoiseWavelength_m / 2^(kTemperatureNoiseOctaves - 1) = 0.125 m.
constexpr double kTemperatureNoiseWavelength_m = 0.5;
constexpr int kTemperatureNoiseOctaves = 3;

// The fractal value noise n(p) in [-1, 1] of the header comment, for a key.
double TemperatureNoise(const core::Vec3& p_m, uint64_t key);

// True bounds of n over an axis-aligned box of the object frame, from the lattice values of the
// cells it touches (each octave's term is a known quintic-fade blend of its cell's 8 values): per
// octave o, its term's (w_o n_o / sum w) largest |second derivative| along any direction and its
// range (max - min); and the steepest slope |grad n| of the sum. An octave whose box spans more
// than 2 cells along an axis takes the cell-independent worst case.
struct NoiseBounds {
  std::array<double, kTemperatureNoiseOctaves> curvature_per_m2{};
  std::array<double, kTemperatureNoiseOctaves> range{};
  double gradient_per_m = 0;
};
NoiseBounds TemperatureNoiseBounds(const core::Vec3& lo_m, const core::Vec3& hi_m, uint64_t key);
// The cell-independent worst case of TemperatureNoiseBounds (any box, any key).
NoiseBounds WorstTemperatureNoiseBounds();

// Scratch of the noise evaluations, owned by the caller (one per thread of work, reused between
// calls and frames): per octave the lattice values of the last cell evaluated (neighbouring
// samples, a pixel's strata or a tile of corners, mostly fall into one cell) and the summaries of
// recently bounded cells (direct mapped). A hit gives the very values a miss computes, so results
// never depend on what the cache holds.
struct TemperatureNoiseCache {
  // The eight lattice values of one cell (x..x+1, y..y+1, z..z+1) of one key, [j][k][i] for
  // (x + i, y + j, z + k).
  struct LatticeCell {
    bool valid = false;
    uint64_t key = 0;
    int64_t x = 0, y = 0, z = 0;
    double value[2][2][2] = {};
  };
  // What the bounds need of one lattice cell's 8 values: the largest difference along each axis
  // (x, y, z), the largest mixed difference of each pair of axes (xy, xz, yz), the smallest and
  // largest value.
  struct CellSummary {
    bool valid = false;
    uint64_t key = 0;
    int64_t x = 0, y = 0, z = 0;
    double d[3] = {}, mixed[3] = {}, lo = 0, hi = 0;
  };
  static constexpr int kCellSummarySlots = 64;
  using CellSummaries = std::array<CellSummary, kCellSummarySlots>;

  std::array<LatticeCell, kTemperatureNoiseOctaves> cells;        // [octave]
  std::array<CellSummaries, kTemperatureNoiseOctaves> summaries;  // [octave][slot]
};

// The temperatures of one world's materials.
class SurfaceTemperatures {
 public:
  explicit SurfaceTemperatures(const scenes::World& world);

  // Base temperature of material `id`, K.
  double Base_K(int material) const { return base_K_[material]; }
  // Temperature at a point of the object's own frame (see the header comment), K; `cache` is
  // the caller's scratch (not shared between threads).
  double At_K(int material, const core::Vec3& p_object_m, TemperatureNoiseCache* cache) const;
  // TemperatureNoiseBounds of material `id`'s noise over a box of the object frame.
  NoiseBounds NoiseBoundsIn(int material, const core::Vec3& lo_m, const core::Vec3& hi_m,
                            TemperatureNoiseCache* cache) const;

 private:
  std::vector<double> base_K_;       // [material]
  std::vector<double> variation_K_;  // [material]
  // [material]: the lattice key of each noise octave (TemperatureNoise's, taken once)
  std::vector<std::array<uint64_t, kTemperatureNoiseOctaves>> key_;
};

}  // namespace tofir::sensors
