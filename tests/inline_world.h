// Analytic scenes written inline in a test (as MuJoCo's tests inline their XML): a scenario YAML
// string, read by the real scenario reader and built by the real world builder, so that a test
// states its whole scene next to the numbers it checks.
#pragma once

#include <cstdint>
#include <string>

#include "core/scenario.h"
#include "scenes/world/world.h"

namespace tofir::testing {

// A scenario and the world BuildWorld makes from it (materials from assets/materials.yaml).
struct InlineWorld {
  core::Scenario scenario;
  scenes::World world;
};

// Reads `yaml` as the scenario file `file_name` (the name error messages carry) and builds its
// world. The text may leave out `rig:`: a world-mounted rig with one sr4000 is then appended,
// since every scenario needs one and most world tests do not care about it.
InlineWorld WorldFromYaml(const std::string& yaml, const std::string& file_name = "inline.yaml");

// The world of a `primitives` scenario with seed `seed`: `world_yaml` holds the keys of its
// `world:` section after `type: primitives`, `objects:` among them, indented as they stand under
// `world:` (two spaces), e.g.
//   PrimitivesWorld(R"(
//     objects:
//       - {shape: box, size_m: [0.1, 60, 60], pose_m: [2.05, 0, 0], reflectance_nir: 0.5}
//   )");
// (the raw string's lines at two spaces' indent). Objects without `material:` are `concrete`.
scenes::World PrimitivesWorld(const std::string& world_yaml, uint64_t seed = 1);

// `v` as YAML text that reads back as the same double (17 significant digits), for scenes whose
// numbers a test computes.
std::string YamlNumber(double v);

}  // namespace tofir::testing
