// `world.type: primitives`: a world of listed analytic shapes (docs/scenario.md), how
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
#include <optional>
#include <string>
#include <vector>

#include "core/config_reader.h"
#include "core/math.h"
#include "scenes/world/generator_config.h"
#include "scenes/world/world.h"

namespace tofir::scenes {

// One analytic object of a `primitives` world (the per-object keys of docs/scenario.md).
struct PrimitiveObjectConfig {
  std::string name;                         // optional label; default "object<i>"
  std::string shape;                        // box | plane | sphere | capsule
  core::Vec3 size_m = core::Vec3(1, 1, 1);  // box: full extents; plane: (x, y, unused); sphere:
                                            // (diameter, -, -); capsule: (diameter, -, total
                                            // length along z)
  core::Vec3 pose_m = core::Vec3::Zero();   // centre in the world frame
  core::Vec3 rpy_deg = core::Vec3::Zero();  // orientation, R = Rz(yaw) Ry(pitch) Rx(roll); a
                                            // plane faces its local +z, so (0, -90, 0) faces a
                                            // camera looking along +x
  std::string material = "concrete";        // name in assets/materials.yaml
  std::optional<double> reflectance_nir;    // overrides of the material, [0, 1]
  std::optional<double> emissivity;         // [0, 1]
  std::optional<double> temperature_c;      // fixed surface temperature
  core::Location where;
};

// Reads parent[key], the list of objects (at least one, unique names).
void ReadPrimitiveObjects(const core::ConfigNode& parent, const char* key,
                          std::vector<PrimitiveObjectConfig>* objects);

// The config of `world.type: primitives`.
struct PrimitivesConfig {
  std::vector<PrimitiveObjectConfig> objects;
  core::Location where;

  template <typename V>
  void Visit(V* v) {
    v->Custom("objects", &objects, ReadPrimitiveObjects, "list", "**required**",
              "at least one object", "the objects, see the table below");
  }
  std::optional<ConfigProblem> CrossKeyProblem() const { return std::nullopt; }
};

// Fills world->statics (and adds derived materials to world->materials). Errors are core::Error
// at the object's `where`: unknown shape or material (listing the known names), sizes <= 0, a
// capsule shorter than its diameter, more than 999 objects.
void GeneratePrimitivesWorld(const PrimitivesConfig& config, uint64_t seed, World* world);

// The mesh of one object in the world frame (exposed for tests and glTF tools).
TriangleMesh MakePrimitiveMesh(const PrimitiveObjectConfig& object);

}  // namespace tofir::scenes
