// Writes the reference statistics of the statistical regression tier (tests/README.md):
//   cmake --build build --target tofir_make_references
//   build/tests/tofir_make_references tests/data/reference
#include <cstdio>
#include <exception>
#include <filesystem>

#include "tests/regression/render_statistics.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s OUTPUT_DIR\n", argv[0]);
    return 2;
  }
  try {
    std::filesystem::create_directories(argv[1]);
    for (const char* sensor : tofir::testing::kReferenceSensors) {
      const auto stats = tofir::testing::RenderStatistics(
          sensor, tofir::testing::kReferenceFirstSeed, tofir::testing::kReferenceSamples);
      for (const auto& [name, s] : stats) {
        const std::string path = (std::filesystem::path(argv[1]) / (name + ".stats")).string();
        tofir::testing::WriteStatistics(path, s);
        std::printf("%s: %d x %d, %d samples\n", path.c_str(), s.width, s.height, s.samples);
      }
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  return 0;
}
