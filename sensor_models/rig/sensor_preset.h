// Sensor presets (docs/architecture.md): one strict YAML file per sensor model in
// assets/sensors/<model>.yaml, holding the camera (intrinsics from a field of view, OpenCV
// distortion, timing, range) and the physics parameters of its response. A scenario's sensor
// entry may override any parameter of its preset by key.
//
// The keys of each sensor type, with their units, defaults, allowed values, meanings and sources,
// are one list: the Describe of its parameter struct (parameter_schema.h) — ToFParameters
// (sensor_models/tof/tof_camera.h), ThermalParameters (thermal/thermal_camera.h),
// StructuredLightParameters (structured_light/structured_light_camera.h). The keys every type
// has (the camera) are in parameter_schema.h; SensorParameterSpecs() collects them all.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "core/camera_model.h"
#include "core/config_reader.h"
#include "core/scenario.h"
#include "sensor_models/rig/parameter_schema.h"

namespace tofir::sensors {

// The parameters of one sensor type (camera keys first, then the type's physics keys); an
// empty list for an unknown type.
const std::vector<ParameterSpec>& SensorParameterSpecs(const std::string& type);
// The keys every type has: type, description and the camera_keys (without defaults or sources).
const std::vector<ParameterSpec>& CameraParameterSpecs();
std::vector<std::string> SensorTypes();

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

// The preset of a type's defaults: every key at its schema default (locations unknown), the
// camera fields derived. An unknown type is a core::Error.
const SensorPreset& DefaultSensorPreset(const std::string& type);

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

// Parameter structs from their schema, for the structs' constructor, FromPreset and Validate. P
// has a member `intrinsics` (derived by the preset) and `template <typename S> static void
// Describe(S*)`.
//
// Fills p's members from the preset's values.
template <typename P>
void LoadParameters(const SensorPreset& preset, P* p);
// Checks every member against its spec; a failure is a core::Error naming the key, located at
// the value's file:line:col when `preset` (the preset p was read from) is given.
template <typename P>
void CheckParameters(const P& p, const SensorPreset* preset = nullptr);
// LoadParameters, then CheckParameters; core::Error when the preset is not of `type`.
template <typename P>
P ParametersFromPreset(const SensorPreset& preset, const std::string& type);

// ---------------------------------------------------------------------------------------------
// Implementation.

namespace schema_internal {

// Sets the members of a struct from a preset.
template <typename P>
class Loader {
 public:
  Loader(const SensorPreset& preset, P* p) : preset_(preset), p_(p) {}
  void Visit(const ParameterSpec&) {}
  template <typename T>
  void Visit(const ParameterSpec& spec, T P::*member) {
    FromNumbers(preset_.Numbers(spec.key), &(p_->*member));
  }
  template <typename E>
  void Visit(const ParameterSpec& spec, E P::*member, const TextChoices<E>& choices) {
    const std::string& text = preset_.Text(spec.key);
    for (const auto& [name, value] : choices) {
      if (name == text) {
        p_->*member = value;
        return;
      }
    }
    TOFIR_CHECK(false && "a text value outside its choices");
  }

 private:
  const SensorPreset& preset_;
  P* p_;
};

// Checks the members of a struct against their specs.
template <typename P>
class Checker {
 public:
  Checker(const P& p, const SensorPreset* preset) : p_(p), preset_(preset) {}
  void Visit(const ParameterSpec&) {}
  template <typename T>
  void Visit(const ParameterSpec& spec, T P::*member) {
    PresetValue value;
    ToNumbers(p_.*member, &value.numbers);
    CheckParameterValue(spec, value, [&](const std::string& m) { Fail(spec.key, m); });
  }
  template <typename E>
  void Visit(const ParameterSpec& spec, E P::*member, const TextChoices<E>& choices) {
    for (const auto& choice : choices) {
      if (choice.second == p_.*member) return;
    }
    Fail(spec.key, "has a value that is not one of its choices");
  }

 private:
  [[noreturn]] void Fail(const std::string& key, const std::string& message) const;
  const P& p_;
  const SensorPreset* preset_;
};

[[noreturn]] void FailParameter(const SensorPreset* preset, const std::string& key,
                                const std::string& message);
// The derived camera model: a positive size and focal length.
void CheckIntrinsics(const core::CameraIntrinsics& intrinsics);

template <typename P>
void Checker<P>::Fail(const std::string& key, const std::string& message) const {
  FailParameter(preset_, key, message);
}

}  // namespace schema_internal

template <typename P>
void LoadParameters(const SensorPreset& preset, P* p) {
  p->intrinsics = preset.intrinsics;
  schema_internal::Loader<P> loader(preset, p);
  P::Describe(&loader);
}

template <typename P>
void CheckParameters(const P& p, const SensorPreset* preset) {
  schema_internal::CheckIntrinsics(p.intrinsics);
  schema_internal::Checker<P> checker(p, preset);
  P::Describe(&checker);
}

template <typename P>
P ParametersFromPreset(const SensorPreset& preset, const std::string& type) {
  if (preset.type != type) {
    throw core::Error("sensor model '" + preset.model + "' is " + preset.type + ", not " + type);
  }
  P p;
  LoadParameters(preset, &p);
  CheckParameters(p, &preset);
  return p;
}

}  // namespace tofir::sensors
