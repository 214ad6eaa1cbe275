// Harness: the material library reader (assets/materials.yaml) from bytes.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.h"
#include "fuzz/fuzz_input.h"
#include "scenes/world/material.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  using namespace tofir;
  try {
    scenes::MaterialLibrary::LoadString(std::string(fuzz::AsText(data, size)), "fuzz-input.yaml");
  } catch (const core::Error&) {
  }
  return 0;
}
