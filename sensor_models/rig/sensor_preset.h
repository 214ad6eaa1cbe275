// Sensor presets (DESIGN.md "Sensor models"): one strict YAML file per sensor model in
// assets/sensors/<model>.yaml, holding the camera (intrinsics from a field of view, OpenCV
// distortion, timing, range) and the physics parameters of its response. A scenario's sensor
// entry may override any parameter of its preset by key.
//
// Keys every preset has (the camera):
//   key            units   meaning
//   type           -       tof | structured_light | thermal (decides the physics keys)
//   description    -       free text
//   width_px       px      image width
//   height_px      px      image height
//   hfov_deg       deg     horizontal field of view (fx = (W/2) / tan(hfov/2))
//   vfov_deg       deg     vertical field of view (fy = (H/2) / tan(vfov/2))
//   distortion     -       OpenCV k1 k2 p1 p2 k3
//   rate_hz        Hz      frame rate
//   time_offset_s  s       start of the first exposure after t = 0
//   max_range_m    m       rays are traced this far; nothing beyond is seen
// The physics keys of each type, with units, ranges and sources, are listed by
// SensorParameterSpecs() (and documented in the preset files themselves).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "core/camera_model.h"
#include "core/config_reader.h"
#include "core/scenario.h"

namespace tofir::sensors {

// What a preset parameter holds.
enum class ParameterKind { kNumber, kInteger, kText };

struct ParameterSpec {
  std::string key;
  ParameterKind kind = ParameterKind::kNumber;
  int arity = 1;                     // numbers per value; 0 = a list of any non-zero length
  core::Range range;                 // for every number
  std::vector<std::string> choices;  // kText: allowed values (empty = any text)
  std::string unit;                  // "m", "Hz", "-" ...
  std::string meaning;
  bool overridable = true;  // `type` is not: it decides which keys exist
};

// The parameters of one sensor type (camera keys first, then the type's physics keys); an
// empty list for an unknown type.
const std::vector<ParameterSpec>& SensorParameterSpecs(const std::string& type);
std::vector<std::string> SensorTypes();

// One parameter's value and where it was set (the preset file, or the scenario override).
struct PresetValue {
  std::vector<double> numbers;  // kNumber / kInteger
  std::string text;             // kText
  core::Location where;
};

struct SensorPreset {
  std::string model;  // file stem, e.g. "sr4000"
  std::string type;   // tof | structured_light | thermal
  std::string description;
  // Derived from the camera keys (recomputed after overrides).
  core::CameraIntrinsics intrinsics;
  double rate_hz = 0;
  double time_offset_s = 0;
  double max_range_m = 0;
  // Every parameter by key, after overrides.
  std::map<std::string, PresetValue> parameters;

  bool Has(const std::string& key) const { return parameters.count(key) != 0; }
  // Typed access; core::Error when the key is missing or has another shape.
  double Number(const std::string& key) const;
  const std::vector<double>& Numbers(const std::string& key) const;
  const std::string& Text(const std::string& key) const;
  const ParameterSpec& Spec(const std::string& key) const;
};

// Reads a preset strictly: unknown keys (with the nearest known one), missing keys, wrong types,
// wrong list lengths and out-of-range values are core::Error at file:line:col.
SensorPreset ReadSensorPreset(const core::ConfigNode& root, const std::string& model);
SensorPreset LoadSensorPresetFile(const std::string& path);
// assets/sensors/<model>.yaml; an unknown model is a core::Error listing the known ones.
SensorPreset LoadSensorPreset(const std::string& model);
// The models in assets/sensors/, sorted.
std::vector<std::string> SensorPresetNames();

// Applies a scenario sensor's overrides: every key must be a parameter of the preset (else
// core::Error at the override's location, suggesting the nearest key), with the parameter's type,
// arity and range. `sensor_name` is used in messages.
void ApplyOverrides(const std::map<std::string, core::OverrideValue>& overrides,
                    const std::string& sensor_name, SensorPreset* preset);
// The preset of a scenario sensor: load (errors at the sensor's location), apply overrides, then
// the sensor's own rate_hz when given.
SensorPreset PresetForSensor(const core::SensorConfig& sensor);

}  // namespace tofir::sensors
