// Harness: the sensor preset reader (assets/sensors/<model>.yaml) from bytes, then the
// parameters of the preset's type as a sensor reads them.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/config_reader.h"
#include "core/error.h"
#include "fuzz/fuzz_input.h"
#include "sensor_models/rig/sensor_preset.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  using namespace tofir;
  try {
    const std::string text(fuzz::AsText(data, size));
    sensors::ReadSensorPreset(core::ConfigNode::LoadString(text, "fuzz-input.yaml"), "fuzz-input");
  } catch (const core::Error&) {
  }
  return 0;
}
