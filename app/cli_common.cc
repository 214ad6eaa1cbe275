#include "app/cli_common.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "core/error.h"
#include "core/threading.h"

namespace tofir::app {

void AddScenarioArgument(CLI::App* command, std::string* scenario) {
  command
      ->add_option("SCENARIO", *scenario,
                   "scenario YAML file (default: the built-in default mine scenario, "
                   "assets/scenarios/mine_default.yaml)")
      ->check(kNonEmptyPath);
}

void AddThreadsOption(CLI::App* command, int* threads) {
  command->add_option("--threads", *threads, "worker threads (default: all cores)")
      ->check(CLI::Range(1, 1024));
}

void AddQualityOption(CLI::App* command, sensors::RenderQuality* quality) {
  command
      ->add_option_function<std::string>(
          "--quality",
          [quality](const std::string& name) { *quality = sensors::ParseRenderQuality(name); },
          "how hard the sensors sample their pixels: draft (one ray per pixel, per ToF bucket, "
          "no adaptive refinement), standard (each preset's sampling; the default) or reference "
          "(brute force, every pixel's full footprint); docs/sensors.md")
      ->check(CLI::IsMember({"draft", "standard", "reference"}));
}

const CLI::Validator kNonEmptyPath(
    [](std::string& text) -> std::string {
      return text.empty() ? "must be a path, got an empty one" : "";
    },
    "PATH");

const CLI::Validator kTime(
    [](std::string& text) -> std::string {
      char* end = nullptr;
      const double t = std::strtod(text.c_str(), &end);
      // The longest scenario lasts 86400 s (core/scenario.cc duration_s); later times would
      // only move the vehicle and people far off (and, at 1e18 s, beyond finite rays).
      if (end == text.c_str() || *end != '\0' || !std::isfinite(t) || t < 0 || t > 86400) {
        return "must be a time in seconds in [0, 86400], got '" + text + "'";
      }
      return "";
    },
    "TIME_S >= 0");

int ThreadCount(int threads) { return threads > 0 ? threads : core::HardwareThreads(); }

void MakeParentFolder(const std::string& file) {
  namespace fs = std::filesystem;
  const fs::path parent = fs::path(file).parent_path();
  if (parent.empty()) return;
  std::error_code ec;
  fs::create_directories(parent, ec);
  if (ec) throw core::Error(core::Location{file, 0, 0}, "cannot create folder: " + ec.message());
}

void ParseShard(const std::string& text, int* index, int* count) {
  const std::size_t slash = text.find('/');
  char* end_i = nullptr;
  char* end_n = nullptr;
  const std::string i = text.substr(0, slash);
  const std::string n = slash == std::string::npos ? "" : text.substr(slash + 1);
  const long vi = std::strtol(i.c_str(), &end_i, 10);
  const long vn = std::strtol(n.c_str(), &end_n, 10);
  if (slash == std::string::npos || i.empty() || n.empty() || *end_i != '\0' || *end_n != '\0' ||
      vn < 1 || vi < 0 || vi >= vn) {
    throw core::Error("--shard must be i/N with 0 <= i < N (e.g. 0/4), got '" + text + "'");
  }
  *index = static_cast<int>(vi);
  *count = static_cast<int>(vn);
}

}  // namespace tofir::app
