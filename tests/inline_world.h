// Analytic scenes written inline in a test (as MuJoCo's tests inline their XML): a scenario YAML
// string, read by the real scenario reader and built by the real world builder, so that a test
// states its whole scene next to the numbers it checks.
#pragma once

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

}  // namespace tofir::testing
