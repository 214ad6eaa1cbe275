#include "tests/inline_world.h"

#include <cstdio>

#include "scenes/world/material.h"
#include "scenes/world/world_builder.h"

namespace tofir::testing {

InlineWorld WorldFromYaml(const std::string& yaml, const std::string& file_name) {
  std::string text = yaml;
  if (text.find("\nrig:") == std::string::npos && text.rfind("rig:", 0) != 0) {
    if (!text.empty() && text.back() != '\n') text += '\n';
    text += "rig:\n  mount: world\n  sensors:\n    - {name: tof, model: sr4000}\n";
  }
  InlineWorld w;
  w.scenario = core::LoadScenarioString(text, file_name);
  w.world = scenes::BuildWorld(w.scenario, scenes::MaterialLibrary::Default());
  return w;
}

scenes::World PrimitivesWorld(const std::string& world_yaml, uint64_t seed) {
  return WorldFromYaml("name: inline\nseed: " + std::to_string(seed) +
                       "\nworld:\n  type: primitives" + world_yaml)
      .world;
}

std::string YamlNumber(double v) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.17g", v);
  return text;
}

}  // namespace tofir::testing
