#include "core/paths.h"

#include <cstdlib>
#include <filesystem>

#include "core/error.h"

namespace tofir::core {

std::string AssetsDir() {
  const char* env = std::getenv("TOFIR_ASSETS");
  if (env != nullptr && env[0] != '\0') return env;
  return TOFIR_SOURCE_ASSETS;
}

std::string AssetPath(const std::string& relative) {
  const std::filesystem::path p = std::filesystem::path(AssetsDir()) / relative;
  if (!std::filesystem::exists(p)) {
    throw Error(Location{p.string(), 0, 0},
                "asset not found (set TOFIR_ASSETS to tofir's assets/ folder)");
  }
  return p.string();
}

std::string DefaultScenarioPath() { return AssetPath("scenarios/mine_default.yaml"); }

const char* Version() { return TOFIR_VERSION; }

}  // namespace tofir::core
