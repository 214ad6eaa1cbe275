// Harness: the glTF prop importer (scenes::ImportGltfProp, as a scenario's `gltf` object uses it)
// on a file holding the bytes: binary glTF when they start with the "glTF" magic, else JSON.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "core/error.h"
#include "fuzz/fuzz_input.h"
#include "scenes/gltf/gltf_io.h"
#include "scenes/world/material.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  using namespace tofir;
  const std::string_view bytes = fuzz::AsText(data, size);
  const bool binary = bytes.substr(0, 4) == "glTF";
  const fuzz::ScratchFolder folder;
  const std::string path = folder.Write(binary ? "prop.glb" : "prop.gltf", bytes);
  scenes::MaterialLibrary materials = scenes::MaterialLibrary::Default();
  try {
    scenes::ImportGltfProp(path, &materials);
  } catch (const core::Error&) {
  }
  return 0;
}
