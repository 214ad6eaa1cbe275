// The mine drift generator (DESIGN.md "Scenes"): `world.type: mine_tunnel`.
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

#include "core/scenario.h"
#include "scenes/world/world.h"

namespace tofir::scenes {

// Fills world->statics. `threads` <= 0 uses all cores. Throws core::Error at config.where for
// parameters out of range or a grid that would exceed 60 M triangles.
void GenerateMineTunnel(const core::WorldConfig& config, uint64_t seed, World* world,
                        int threads = 0);

// Height of the spring line (top of the vertical walls) of the nominal cross-section, m.
double MineTunnelSpringHeight(const core::WorldConfig& config);

}  // namespace tofir::scenes
