// The mine drift generator (docs/architecture.md): `world.type: mine_tunnel`.
//
// Layout. The drift runs along +x from x = 0 to length_m, centred on y = 0, floor at z = 0.
// Its nominal cross-section has vertical walls at y = +-width_m / 2 up to the spring line at
// height_m - rise and an elliptic arched roof of rise = min(0.2 width_m, 0.4 height_m) whose
// crown is at height_m. Both ends are closed by rock faces.
//
//   parameter          | unit | meaning
//   length_m           | m    | drift length (x from 0 to length_m)
//   width_m, height_m  | m    | nominal width and crown height
//   roughness_m        | m    | RMS of the rock displacement (fractal gradient noise along the
//                      |      | wall normal, 6 octaves of 4 m down to 0.125 m wavelength with
//                      |      | amplitude halving per octave, clipped at 3 x RMS)
//   mesh_resolution_m  | m    | rock grid spacing (floor: twice that)
//   support_spacing_m  | m    | steel arch sets or timber sets at x = k * spacing (0 = none)
//   support_type       | -    | steel | timber
//   lamp_spacing_m     | m    | roof lamps (hot glass) at x = (k + 1/2) * spacing (0 = none)
//   cubby_spacing_m    | m    | side openings at x = (k + 1/2) * spacing: cubbies alternate
//                      |      | left, right, and every third is a cross-cut through both walls
//   duct, rails        | bool | ventilation duct under the roof (left of the crown); rails
//   muck_piles         | -    | piles of broken rock (in free cubbies, else against the right
//                      |      | wall between supports)
//   parked_machines    | -    | utility vehicles with hot engines (class machine), parked in
//                      |      | cubbies where they fit, else along the left wall
//
// Other fixed features: floor with two wheel ruts (around y = +-0.8 m) and puddles in them;
// roof bolts (1 m rows) and weld mesh on the arch; a compressed-air and a water pipe on the right
// wall (z = 2.0 m and 2.25 m, above head height); two power cables sagging between hangers on the
// left wall (about z = 2.1 m); everything stays inside the supports' clearance.
//
// Every feature is its own StaticObject with its own instance id (a lamp's glass and housing,
// and the parts of one parked machine, share one). The rock grid is built row by row with
// core::ParallelFor; every row depends only on its index, so the world is bit-identical for any
// thread count, and the same seed gives the same world.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/config_reader.h"
#include "scenes/world/generator_config.h"
#include "scenes/world/world.h"

namespace tofir::scenes {

// steel | timber
const std::vector<std::string>& SupportTypeNames();

// Above this estimated number of wall triangles a tunnel would need several GB for its mesh and
// BVH; the memory goal is < 1 GB for a 200 m tunnel at 5 cm (about 3 M triangles).
constexpr double kMaxTunnelWallTriangles = 2e7;

// The config of `world.type: mine_tunnel`: the keys of docs/scenario.md, listed once in Visit.
struct MineTunnelConfig {
  double length_m = 120.0;
  double width_m = 5.0;
  double height_m = 4.0;
  double roughness_m = 0.08;        // RMS displacement of the rock walls
  double mesh_resolution_m = 0.05;  // wall mesh spacing
  double rock_temperature_c = 24.0;
  double support_spacing_m = 12.0;     // 0 = no supports
  std::string support_type = "steel";  // SupportTypeNames()
  double lamp_spacing_m = 25.0;        // 0 = no lamps
  double cubby_spacing_m = 40.0;       // 0 = no side cubbies
  bool duct = true;                    // ventilation duct along the roof
  bool rails = false;
  int muck_piles = 2;
  int parked_machines = 1;
  core::Location where;  // of the world section: generation errors point here

  template <typename V>
  void Visit(V* v) {
    using core::Range;
    v->Number("length_m", &length_m, "m", Range::Closed(10, 2000),
              "drift length along x, from x = 0");
    v->Number("width_m", &width_m, "m", Range::Closed(2, 20),
              "drift width at the floor, centred on y = 0");
    v->Number("height_m", &height_m, "m", Range::Closed(2, 10),
              "height at the crown of the arched roof");
    v->Number("roughness_m", &roughness_m, "m", Range::Closed(0, 0.5),
              "RMS displacement of the rock walls (fractal noise); at most 0.05 · min(`width_m`, "
              "`height_m`)");
    v->Number("mesh_resolution_m", &mesh_resolution_m, "m", Range::Closed(0.01, 1),
              "spacing of the wall mesh; see the budget below");
    v->Number("rock_temperature_c", &rock_temperature_c, "°C", Range::Closed(-50, 100),
              "rock surface temperature");
    v->Spacing("support_spacing_m", &support_spacing_m,
               "steel sets or timber props at x = k · spacing, k = 1, 2, … below `length_m`");
    v->Word("support_type", &support_type, SupportTypeNames(), "kind of support");
    v->Spacing("lamp_spacing_m", &lamp_spacing_m, "roof lamps every so many metres");
    v->Spacing("cubby_spacing_m", &cubby_spacing_m,
               "side cubbies/intersections every so many metres");
    v->Flag("duct", &duct, "ventilation duct along the roof");
    v->Flag("rails", &rails, "rails on the floor");
    v->Integer("muck_piles", &muck_piles, 0, 100, "number of muck piles along the drift");
    v->Integer("parked_machines", &parked_machines, 0, 20, "parked machines with hot engines");
  }
  // The rules across keys: the wall mesh budget, roughness against the cross-section.
  std::optional<ConfigProblem> CrossKeyProblem() const;
};

// The wall mesh budget's estimate: (length / res) rings of (perimeter / res) vertices, two
// triangles each, with perimeter 2 (width + height).
double MineTunnelWallTriangles(const MineTunnelConfig& config);

// Fills world->statics. `threads` <= 0 uses all cores. Throws core::Error at config.where for a
// config that breaks a rule of the schema (ValidateConfigOrThrow).
void GenerateMineTunnel(const MineTunnelConfig& config, uint64_t seed, World* world,
                        int threads = 0);

// Height of the spring line (top of the vertical walls) of the nominal cross-section, m.
double MineTunnelSpringHeight(const MineTunnelConfig& config);

}  // namespace tofir::scenes
