#include "sensor_models/rig/sensor_preset.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <stdexcept>

#include "core/error.h"
#include "core/limits.h"
#include "core/message_text.h"
#include "core/paths.h"
#include "sensor_models/structured_light/structured_light_camera.h"
#include "sensor_models/thermal/thermal_camera.h"
#include "sensor_models/tof/tof_camera.h"

namespace tofir::sensors {
namespace {

using core::Range;

const std::vector<std::string>& Types() {
  static const std::vector<std::string> types = {"structured_light", "thermal", "tof"};
  return types;
}

// Each type's Describe list (the parameter structs' schemas).
template <typename P>
std::vector<ParameterSpec> Collect() {
  schema_internal::SpecCollector collector;
  P::Describe(&collector);
  return collector.specs;
}

std::vector<ParameterSpec> DescribedSpecs(const std::string& type) {
  if (type == "tof") return Collect<ToFParameters>();
  if (type == "thermal") return Collect<ThermalParameters>();
  if (type == "structured_light") return Collect<StructuredLightParameters>();
  return {};
}

std::string ArityText(int arity) {
  if (arity == 0) return "a list of numbers";
  if (arity == 1) return "a number";
  return "a list of " + std::to_string(arity) + " numbers";
}

std::string NumbersText(const std::vector<double>& v) {
  if (v.size() == 1) return core::FormatNumber(v[0]);
  std::vector<std::string> words;
  for (double x : v) words.push_back(core::FormatNumber(x));
  return "[" + core::JoinWords(words, ", ") + "]";
}

const ParameterSpec* FindSpec(const std::string& type, const std::string& key) {
  for (const ParameterSpec& s : SensorParameterSpecs(type)) {
    if (s.key == key) return &s;
  }
  return nullptr;
}

// The key an image size error points at: width_px when a scenario overrides it (its location is
// not in the preset's own file, where `type` is, as `type` cannot be overridden), else height_px.
const char* SizeKeyToBlame(const SensorPreset& p) {
  const auto file_of = [&](const char* key) {
    const auto it = p.parameters.find(key);
    return it == p.parameters.end() ? std::string() : it->second.where.file;
  };
  const std::string width_file = file_of("width_px");
  return !width_file.empty() && width_file != file_of("type") ? "width_px" : "height_px";
}

// Recomputes the fields derived from the camera keys; core::Error when the image has more than
// core::kMaxSensorPixels.
void Derive(SensorPreset* p) {
  p->description = p->Text("description");
  const int w = static_cast<int>(p->Number("width_px"));
  const int h = static_cast<int>(p->Number("height_px"));
  if (int64_t{w} * h > core::kMaxSensorPixels) {
    schema_internal::FailParameter(p, SizeKeyToBlame(*p),
                                   "makes an image of " + std::to_string(w) + " x " +
                                       std::to_string(h) + " = " + std::to_string(int64_t{w} * h) +
                                       " pixels, more than the limit of " +
                                       std::to_string(core::kMaxSensorPixels) +
                                       " (4 Mpx, e.g. 2048 x 2048; docs/scenario.md \"Limits\")");
  }
  p->intrinsics =
      core::CameraIntrinsics::FromFov(w, h, p->Number("hfov_deg"), p->Number("vfov_deg"));
  const std::vector<double>& d = p->Numbers("distortion");
  std::copy(d.begin(), d.end(), p->intrinsics.distortion.begin());
  p->rate_hz = p->Number("rate_hz");
  p->time_offset_s = p->Number("time_offset_s");
  p->max_range_m = p->Number("max_range_m");
}

bool ValidModelName(const std::string& model) {
  if (model.empty()) return false;
  for (char c : model) {
    if (!(std::islower(static_cast<unsigned char>(c)) ||
          std::isdigit(static_cast<unsigned char>(c)) || c == '_')) {
      return false;
    }
  }
  return true;
}

}  // namespace

std::vector<std::string> SensorTypes() { return Types(); }

ParameterSpec NumberParam(std::string key, int arity) {
  ParameterSpec s;
  s.key = std::move(key);
  s.kind = ParameterKind::kNumber;
  s.arity = arity;
  return s;
}

ParameterSpec IntegerParam(std::string key) {
  ParameterSpec s = NumberParam(std::move(key), 1);
  s.kind = ParameterKind::kInteger;
  return s;
}

ParameterSpec TextParam(std::string key) {
  ParameterSpec s;
  s.key = std::move(key);
  s.kind = ParameterKind::kText;
  return s;
}

ParameterSpec& ParameterSpec::Increasing() {
  return Require(
      [](const std::vector<double>& v) {
        return std::adjacent_find(v.begin(), v.end(), std::greater_equal<double>()) == v.end();
      },
      "increasing");
}

ParameterSpec& ParameterSpec::SquareNumber() {
  return Require(
      [](const std::vector<double>& v) {
        const double n = std::round(std::sqrt(v.at(0)));
        return n * n == v[0];
      },
      "a square number (n x n strata)");
}

namespace camera_keys {
ParameterSpec WidthPx() {
  return IntegerParam("width_px")
      .Unit("px")
      .Within(Range::Closed(1, 8192))
      .Meaning("image width; width_px x height_px at most 4194304 (4 Mpx)");
}
ParameterSpec HeightPx() {
  return IntegerParam("height_px")
      .Unit("px")
      .Within(Range::Closed(1, 8192))
      .Meaning("image height; width_px x height_px at most 4194304 (4 Mpx)");
}
ParameterSpec HfovDeg() {
  return NumberParam("hfov_deg")
      .Unit("deg")
      .Within(Range::Open(0, 180))
      .Meaning("horizontal field of view: fx = (W/2) / tan(hfov/2)");
}
ParameterSpec VfovDeg() {
  return NumberParam("vfov_deg")
      .Unit("deg")
      .Within(Range::Open(0, 180))
      .Meaning("vertical field of view: fy = (H/2) / tan(vfov/2)");
}
ParameterSpec Distortion() {
  return NumberParam("distortion", 5)
      .Within(Range::Closed(-10, 10))
      .Meaning("OpenCV k1 k2 p1 p2 k3");
}
ParameterSpec RateHz() {
  return NumberParam("rate_hz")
      .Unit("Hz")
      .Within(Range{0, 1000, true, false})
      .Meaning("frame rate");
}
ParameterSpec TimeOffsetS() {
  return NumberParam("time_offset_s")
      .Unit("s")
      .Within(Range::Closed(-10, 10))
      .Meaning("start of the first exposure after t = 0");
}
ParameterSpec MaxRangeM() {
  return NumberParam("max_range_m")
      .Unit("m")
      .Within(Range{0, 1e5, true, false})
      .Meaning("rays are traced this far; nothing beyond is seen");
}
}  // namespace camera_keys

const std::vector<ParameterSpec>& CameraParameterSpecs() {
  static const std::vector<ParameterSpec> specs = {
      TextParam("type").Choices(Types()).NotOverridable().Meaning(
          "sensor type; decides the physics keys"),
      TextParam("description").Meaning("free text"),
      camera_keys::WidthPx(),
      camera_keys::HeightPx(),
      camera_keys::HfovDeg(),
      camera_keys::VfovDeg(),
      camera_keys::Distortion(),
      camera_keys::RateHz(),
      camera_keys::TimeOffsetS(),
      camera_keys::MaxRangeM(),
  };
  return specs;
}

void CheckParameterValue(const ParameterSpec& spec, const PresetValue& value,
                         const std::function<void(const std::string&)>& fail) {
  if (spec.kind == ParameterKind::kText) {
    if (spec.choices.empty()) return;
    const std::string& text = value.text;
    if (std::find(spec.choices.begin(), spec.choices.end(), text) != spec.choices.end()) return;
    std::string message =
        "must be one of " + core::JoinWords(spec.choices, " | ") + ", got " + core::Quoted(text);
    const std::string nearest = core::NearestWord(text, spec.choices);
    if (!nearest.empty()) message += " (did you mean '" + nearest + "'?)";
    fail(message);
    return;
  }
  const std::vector<double>& v = value.numbers;
  if (spec.arity == 0 ? v.empty() : static_cast<int>(v.size()) != spec.arity) {
    fail("must be " + ArityText(spec.arity) + ", got " + std::to_string(v.size()) +
         (v.size() == 1 ? " number" : " numbers"));
  }
  for (double x : v) {
    if (spec.kind == ParameterKind::kInteger && x != std::floor(x)) {
      fail("must be an integer, got " + core::FormatNumber(x));
    }
    if (!spec.range.Contains(x)) {
      fail("must be " + spec.range.ToString() + ", got " + core::FormatNumber(x));
    }
  }
  if (spec.requirement.holds && !spec.requirement.holds(v)) {
    fail("must be " + spec.requirement.text + ", got " + NumbersText(v));
  }
}

namespace schema_internal {

void SpecCollector::Add(const ParameterSpec& spec) {
  // A default must pass its own checks (and exist).
  PresetValue value{spec.default_numbers, spec.default_text, {}};
  CheckParameterValue(spec, value, [&](const std::string& message) {
    throw std::logic_error("the schema default of " + spec.key + " " + message);
  });
  specs.push_back(spec);
}

void FailParameter(const SensorPreset* preset, const std::string& key, const std::string& message) {
  if (preset == nullptr) throw core::Error(key + " " + message);
  const auto it = preset->parameters.find(key);
  throw core::Error(it == preset->parameters.end() ? core::Location{} : it->second.where,
                    "sensor model '" + preset->model + "': " + key + " " + message);
}

void CheckIntrinsics(const core::CameraIntrinsics& k) {
  if (!(k.width >= 1 && k.height >= 1 && k.fx > 0 && k.fy > 0)) {
    throw core::Error(
        "intrinsics must have a positive size (width_px, height_px) and focal length");
  }
}

}  // namespace schema_internal

const std::vector<ParameterSpec>& SensorParameterSpecs(const std::string& type) {
  static const std::map<std::string, std::vector<ParameterSpec>> specs = [] {
    std::map<std::string, std::vector<ParameterSpec>> m;
    for (const std::string& name : Types()) {
      std::vector<ParameterSpec> all(CameraParameterSpecs().begin(),
                                     CameraParameterSpecs().begin() + 2);  // type, description
      all[0].default_text = name;
      const std::vector<ParameterSpec> described = DescribedSpecs(name);
      all.insert(all.end(), described.begin(), described.end());
      // Every type lists the camera keys first, in order.
      TOFIR_CHECK(all.size() >= CameraParameterSpecs().size());
      for (std::size_t i = 0; i < CameraParameterSpecs().size(); ++i) {
        TOFIR_CHECK(all[i].key == CameraParameterSpecs()[i].key);
      }
      m[name] = all;
    }
    return m;
  }();
  static const std::vector<ParameterSpec> none;
  const auto it = specs.find(type);
  return it == specs.end() ? none : it->second;
}

const SensorPreset& DefaultSensorPreset(const std::string& type) {
  static const std::map<std::string, SensorPreset> presets = [] {
    std::map<std::string, SensorPreset> m;
    for (const std::string& name : Types()) {
      SensorPreset& p = m[name];
      p.model = "default_" + name;
      p.type = name;
      for (const ParameterSpec& spec : SensorParameterSpecs(name)) {
        p.parameters[spec.key] = PresetValue{spec.default_numbers, spec.default_text, {}};
      }
      Derive(&p);
    }
    return m;
  }();
  const auto it = presets.find(type);
  if (it == presets.end()) throw core::Error("unknown sensor type '" + type + "'");
  return it->second;
}

const ParameterSpec& SensorPreset::Spec(const std::string& key) const {
  const ParameterSpec* s = FindSpec(type, key);
  if (s == nullptr) {
    throw core::Error("sensor model '" + model + "' (" + type + ") has no parameter '" + key + "'");
  }
  return *s;
}

const std::vector<double>& SensorPreset::Numbers(const std::string& key) const {
  const auto it = parameters.find(key);
  if (it == parameters.end() || Spec(key).kind == ParameterKind::kText) {
    throw core::Error("sensor model '" + model + "' has no numeric parameter '" + key + "'");
  }
  return it->second.numbers;
}

double SensorPreset::Number(const std::string& key) const {
  const std::vector<double>& v = Numbers(key);
  if (v.size() != 1) {
    throw core::Error("sensor model '" + model + "': parameter '" + key + "' is a list");
  }
  return v[0];
}

const std::string& SensorPreset::Text(const std::string& key) const {
  const auto it = parameters.find(key);
  if (it == parameters.end() || Spec(key).kind != ParameterKind::kText) {
    throw core::Error("sensor model '" + model + "' has no text parameter '" + key + "'");
  }
  return it->second.text;
}

SensorPreset ReadSensorPreset(const core::ConfigNode& root, const std::string& model) {
  if (!root.IsMap()) root.Fail("must be a map of sensor parameters");
  SensorPreset p;
  p.model = model;
  if (!root.Has("type")) {
    root.FailKey("type", "is required: one of " + core::JoinWords(Types(), " | "));
  }
  p.type = root.GetEnum("type", "", Types());
  for (const ParameterSpec& spec : SensorParameterSpecs(p.type)) {
    const core::ConfigNode child = root.Child(spec.key);  // required: presets list every key
    PresetValue value;
    value.where = child.location();
    if (spec.kind == ParameterKind::kText) {
      value.text = child.As<std::string>();
    } else if (spec.arity == 1) {
      value.numbers = {spec.kind == ParameterKind::kInteger
                           ? static_cast<double>(child.As<int64_t>())
                           : child.As<double>()};
    } else {
      if (!child.IsSequence()) child.Fail("must be " + ArityText(spec.arity));
      value.numbers = child.As<std::vector<double>>();
    }
    CheckParameterValue(spec, value, [&](const std::string& message) { child.Fail(message); });
    p.parameters[spec.key] = value;
  }
  root.Finish();
  Derive(&p);
  return p;
}

SensorPreset LoadSensorPresetFile(const std::string& path) {
  const std::string model = std::filesystem::path(path).stem().string();
  return ReadSensorPreset(core::ConfigNode::LoadFile(path), model);
}

std::vector<std::string> SensorPresetNames() {
  std::vector<std::string> names;
  const std::filesystem::path dir = std::filesystem::path(core::AssetsDir()) / "sensors";
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    if (entry.path().extension() == ".yaml") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

SensorPreset LoadSensorPreset(const std::string& model) {
  const std::vector<std::string> known = SensorPresetNames();
  if (!ValidModelName(model) || std::find(known.begin(), known.end(), model) == known.end()) {
    std::string message = "unknown sensor model " + core::Quoted(model);
    const std::string nearest = core::NearestWord(model, known);
    if (!nearest.empty()) message += " (did you mean '" + nearest + "'?)";
    message += "; known models: " + core::JoinWords(known, ", ");
    throw core::Error(message);
  }
  return LoadSensorPresetFile(core::AssetPath("sensors/" + model + ".yaml"));
}

void ApplyOverrides(const std::map<std::string, core::OverrideValue>& overrides,
                    const std::string& sensor_name, SensorPreset* preset) {
  const std::string who = "sensor '" + sensor_name + "' (model " + preset->model + ")";
  for (const auto& [key, value] : overrides) {
    auto fail = [&, &key = key, &value = value](const std::string& message) {
      throw core::Error(value.where, who + ": " + key + " " + message);
    };
    const ParameterSpec* spec = FindSpec(preset->type, key);
    if (spec == nullptr) {
      std::vector<std::string> keys;
      for (const ParameterSpec& s : SensorParameterSpecs(preset->type)) {
        if (s.overridable) keys.push_back(s.key);
      }
      std::string message = who + ": " + core::Quoted(key) + " is not a parameter of this model";
      const std::string nearest = core::NearestWord(key, keys);
      if (!nearest.empty()) message += " (did you mean '" + nearest + "'?)";
      message += "; parameters: " + core::JoinWords(keys, " ");
      throw core::Error(value.where, message);
    }
    if (!spec->overridable) fail("cannot be overridden (it decides which parameters exist)");
    PresetValue v;
    v.where = value.where;
    if (spec->kind == ParameterKind::kText) {
      if (!value.is_text) fail("must be text, got a number");
      v.text = value.text;
    } else {
      if (value.is_text) fail("must be " + ArityText(spec->arity) + ", got '" + value.text + "'");
      v.numbers = value.numbers;
    }
    CheckParameterValue(*spec, v, fail);
    preset->parameters[key] = v;
  }
  Derive(preset);
}

SensorPreset PresetForSensor(const core::SensorConfig& sensor) {
  SensorPreset preset;
  try {
    preset = LoadSensorPreset(sensor.model);
  } catch (const core::Error& e) {
    // A bad model name is the scenario's error: report it there.
    if (!e.where().Known())
      throw core::Error(sensor.where, "sensor '" + sensor.name + "': " + e.message());
    throw;
  }
  ApplyOverrides(sensor.overrides, sensor.name, &preset);
  if (sensor.rate_hz) {
    preset.rate_hz = *sensor.rate_hz;
    preset.parameters["rate_hz"].numbers = {*sensor.rate_hz};
    preset.parameters["rate_hz"].where = sensor.where;
  }
  return preset;
}

}  // namespace tofir::sensors
