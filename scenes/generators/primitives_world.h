// `world.type: primitives`: a world of listed analytic shapes (DESIGN.md "Scenario files"), how
// users and tests build scenes with known answers (a wall at a known distance, a plate at a
// known temperature).
//
// Shape conventions (all in the object's local frame, which is placed at pose_m with
// orientation RotationFromRpyDeg(rpy_deg), i.e. R = Rz(yaw) Ry(pitch) Rx(roll)):
//   box      size_m = full extents (x, y, z), centred at the origin.
//   plane    a rectangle size_m.x by size_m.y in the local z = 0 plane, centred at the origin,
//            facing local +z (its vertices are counter-clockwise seen from +z); size_m.z is
//            unused. A wall facing a camera that looks along +x is rpy_deg (0, -90, 0).
//   sphere   diameter size_m.x (size_m.y and .z unused), 64 x 32 facets with their vertices on
//            the sphere: every facet lies within 0.25 % of the radius inside it.
//   capsule  diameter size_m.x, total length size_m.z (tip to tip, >= the diameter) along
//            local z; size_m.y unused.
// Material: by name from the library. Any override (reflectance_nir, emissivity,
// temperature_c) makes a derived material "<material>#<object name>" (temperature_c makes its
// temperature fixed). Objects get instance ids 1, 2, ... in list order.
#pragma once

#include <cstdint>

#include "core/scenario.h"
#include "scenes/world/world.h"

namespace tofir::scenes {

// Fills world->statics (and adds derived materials to world->materials). Errors are core::Error
// at the object's `where`: unknown shape or material (listing the known names), sizes <= 0, a
// capsule shorter than its diameter, more than 999 objects.
void GeneratePrimitivesWorld(const core::WorldConfig& config, uint64_t seed, World* world);

// The mesh of one object in the world frame (exposed for tests and glTF tools).
TriangleMesh MakePrimitiveMesh(const core::PrimitiveObjectConfig& object);

}  // namespace tofir::scenes
