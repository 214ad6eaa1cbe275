// Where tofir finds its assets (scenarios, sensor presets, materials, models).
#pragma once

#include <string>

namespace tofir::core {

// $TOFIR_ASSETS when set, else the source tree's assets/ folder the binary was built from.
std::string AssetsDir();
// A path inside the assets folder; throws core::Error when it does not exist.
std::string AssetPath(const std::string& relative);
// The built-in default scenario (assets/scenarios/mine_default.yaml).
std::string DefaultScenarioPath();
// "0.1.0"
const char* Version();

}  // namespace tofir::core
