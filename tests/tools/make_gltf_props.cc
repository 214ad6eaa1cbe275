// Writes the glTF props of assets/props/ (tests/tools/gltf_props.h):
//   tofir_make_gltf_props [FOLDER]      (default: the source tree's assets/props)
#include <cstdio>
#include <string>

#include "core/error.h"
#include "scenes/gltf/gltf_io.h"
#include "tests/tools/gltf_props.h"

int main(int argc, char** argv) {
  if (argc > 2 || (argc == 2 && argv[1][0] == '-')) {
    std::fprintf(stderr, "usage: tofir_make_gltf_props [FOLDER]\n");
    return 2;
  }
  const std::string folder = argc == 2 ? argv[1] : TOFIR_SOURCE_DIR "/assets/props";
  try {
    for (const tofir::testing::GltfProp& prop : tofir::testing::AllGltfProps()) {
      const std::string path = folder + "/" + prop.file_name;
      tofir::scenes::ExportGlb(prop.world, tofir::scenes::WorldPose{}, path);
      std::printf("wrote %s (%zu triangles)\n", path.c_str(), prop.world.TriangleCount());
    }
  } catch (const tofir::core::Error& e) {
    std::fprintf(stderr, "tofir_make_gltf_props: %s\n", e.what());
    return 1;
  }
  return 0;
}
