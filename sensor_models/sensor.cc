#include "sensor_models/sensor.h"

#include "sensor_models/structured_light/structured_light_camera.h"
#include "sensor_models/thermal/thermal_camera.h"
#include "sensor_models/tof/tof_camera.h"

namespace tofir::sensors {
namespace {

// The factory of a camera class constructed from its parameters' FromPreset at a quality
// (Parameters::ApplyQuality) and a medium.
template <typename Camera, typename Parameters>
SensorFactory CameraFactory() {
  return [](const SensorPreset& preset, const ParticipatingMedium& medium, RenderQuality quality) {
    Parameters params = Parameters::FromPreset(preset);
    params.ApplyQuality(quality);
    return std::unique_ptr<Sensor>(std::make_unique<Camera>(params, medium));
  };
}

}  // namespace

const std::map<std::string, SensorFactory>& SensorRegistry() {
  // One line per sensor type (docs/sensors.md "Adding a sensor model").
  static const std::map<std::string, SensorFactory> registry = {
      {"structured_light", CameraFactory<StructuredLightCamera, StructuredLightParameters>()},
      {"thermal", CameraFactory<ThermalCamera, ThermalParameters>()},
      {"tof", CameraFactory<ToFCamera, ToFParameters>()},
  };
  return registry;
}

std::unique_ptr<Sensor> MakeSensor(const SensorPreset& preset, const ParticipatingMedium& medium,
                                   RenderQuality quality) {
  const std::map<std::string, SensorFactory>& registry = SensorRegistry();
  const auto it = registry.find(preset.type);
  return it == registry.end() ? nullptr : it->second(preset, medium, quality);
}

}  // namespace tofir::sensors
