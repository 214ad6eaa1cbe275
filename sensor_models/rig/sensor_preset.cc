#include "sensor_models/rig/sensor_preset.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "core/error.h"
#include "core/paths.h"

namespace tofir::sensors {
namespace {

using core::Range;

ParameterSpec Number(std::string key, int arity, Range range, std::string unit,
                     std::string meaning) {
  ParameterSpec s;
  s.key = std::move(key);
  s.kind = ParameterKind::kNumber;
  s.arity = arity;
  s.range = range;
  s.unit = std::move(unit);
  s.meaning = std::move(meaning);
  return s;
}

ParameterSpec Integer(std::string key, Range range, std::string unit, std::string meaning) {
  ParameterSpec s = Number(std::move(key), 1, range, std::move(unit), std::move(meaning));
  s.kind = ParameterKind::kInteger;
  return s;
}

ParameterSpec Text(std::string key, std::vector<std::string> choices, std::string meaning) {
  ParameterSpec s;
  s.key = std::move(key);
  s.kind = ParameterKind::kText;
  s.arity = 1;
  s.choices = std::move(choices);
  s.unit = "-";
  s.meaning = std::move(meaning);
  return s;
}

const std::vector<std::string>& Types() {
  static const std::vector<std::string> types = {"structured_light", "thermal", "tof"};
  return types;
}

// Keys of every preset: the camera.
std::vector<ParameterSpec> CameraSpecs() {
  ParameterSpec type = Text("type", Types(), "sensor type; decides the physics keys");
  type.overridable = false;
  return {
      type,
      Text("description", {}, "free text"),
      Integer("width_px", Range::Closed(1, 8192), "px", "image width"),
      Integer("height_px", Range::Closed(1, 8192), "px", "image height"),
      Number("hfov_deg", 1, Range::Open(0, 180), "deg", "horizontal field of view"),
      Number("vfov_deg", 1, Range::Open(0, 180), "deg", "vertical field of view"),
      Number("distortion", 5, Range::Closed(-10, 10), "-", "OpenCV k1 k2 p1 p2 k3"),
      Number("rate_hz", 1, Range{0, 1000, true, false}, "Hz", "frame rate"),
      Number("time_offset_s", 1, Range::Closed(-10, 10), "s", "start of the first exposure"),
      Number("max_range_m", 1, Range{0, 1e5, true, false}, "m", "rays are traced this far"),
  };
}

std::vector<ParameterSpec> TofSpecs() {
  return {
      Number("modulation_mhz", 1, Range{0, 1000, true, false}, "MHz",
             "modulation frequency; unambiguous range c / (2 f)"),
      Number("modulation_choices_mhz", 0, Range{0, 1000, true, false}, "MHz",
             "frequencies the camera can be set to"),
      Number("integration_time_s", 1, Range{0, 1, true, false}, "s",
             "integration time of each of the four buckets"),
      Number("readout_time_s", 1, Range::Closed(0, 1), "s", "readout time after each bucket"),
      Number("focal_length_mm", 1, Range::Positive(), "mm", "lens focal length"),
      Number("pixel_pitch_um", 1, Range::Positive(), "um", "pixel pitch"),
      Number("led_wavelength_nm", 1, Range::Positive(), "nm", "illumination wavelength"),
      Number("led_power_w", 1, Range::Positive(), "W", "optical power of the LED array"),
      Number("led_half_angle_deg", 1, Range::Open(0, 90), "deg",
             "half angle of the illumination cone"),
      Number("full_well_e", 1, Range::Positive(), "e-", "electrons per bucket at saturation"),
      Number("read_noise_e", 1, Range::NonNegative(), "e-", "read noise per bucket, RMS"),
      Integer("adc_bits", Range::Closed(1, 32), "bit", "ADC resolution"),
      Number("accuracy_m", 1, Range::NonNegative(), "m", "datasheet absolute accuracy"),
      Number("noise_sigma_m", 1, Range::NonNegative(), "m", "datasheet repeatability (1 sigma)"),
      Number("f_number", 1, Range::Positive(), "-", "lens aperture (f-number)"),
      Number("quantum_efficiency", 1, Range{0, 1, true, false}, "-",
             "quantum efficiency x fill factor at the LED wavelength"),
      Number("demodulation_contrast", 1, Range{0, 1, true, false}, "-",
             "modulation depth of the correlation buckets (Lange 2000)"),
      Number("led_overlap_distance_m", 1, Range::Positive(), "m",
             "near-field overlap of LED cone and view: xi = (1 - exp(-r / r0))^2"),
      Number("ambient_irradiance_w_m2", 1, Range::NonNegative(), "W/m^2",
             "in-band ambient irradiance on surfaces (mine lamps, cap lamps)"),
      Number("min_snr", 1, Range::NonNegative(), "-",
             "phase SNR sqrt(2) A / sqrt(B + read^2) below which a pixel is invalid"),
      Integer("samples_per_pixel", Range::Closed(1, 256), "-",
              "footprint rays per pixel per bucket (a square number: n x n strata)"),
      Text("sampling", {"adaptive", "brute_force"},
           "adaptive: extra rays only at edges and per bucket only where the scene moves"),
      Text("multipath", {"off", "one_bounce"}, "one diffuse surface bounce (secondary rays)"),
      Integer("multipath_samples", Range::Closed(1, 1024), "-", "bounce rays per pixel"),
  };
}

std::vector<ParameterSpec> StructuredLightSpecs() {
  return {
      Number("baseline_m", 1, Range::Positive(), "m", "projector to IR camera baseline"),
      Number("disparity_step_px", 1, Range::Positive(), "px", "disparity quantisation"),
      Number("valid_range_m", 2, Range::Positive(), "m", "nearest and farthest valid depth"),
      Number("axial_noise_coeffs", 3, Range::Any(), "m, 1/m, m",
             "Nguyen 2012: sigma_z = a + b (z - c)^2 with [a, b, c]"),
      Number("axial_noise_angle_coeff", 1, Range::NonNegative(), "m^1.5",
             "Nguyen 2012: angle term (k / sqrt z) theta^2 / (pi/2 - theta)^2 of sigma_z"),
      Number("lateral_noise_coeffs_px", 2, Range::NonNegative(), "px",
             "Nguyen 2012: sigma_L = a + b theta / (pi/2 - theta) px with [a, b]"),
      Number("max_incidence_deg", 1, Range::Open(0, 90), "deg",
             "incidence at the camera or the projector beyond which a pixel is invalid"),
      Number("projector_wavelength_nm", 1, Range::Positive(), "nm", "pattern wavelength"),
      Number("contrast_threshold", 1, Range::Closed(0, 1), "-",
             "pattern contrast S / (S + B) below which a pixel drops out"),
      Number("overlap_distance_m", 1, Range::Positive(), "m",
             "near-field overlap of projector beam and camera view in the backscatter B"),
  };
}

std::vector<ParameterSpec> ThermalSpecs() {
  return {
      Number("band_um", 2, Range::Positive(), "um", "spectral band, lower and upper wavelength"),
      Number("netd_k", 1, Range::NonNegative(), "K", "noise-equivalent temperature difference"),
      Number("accuracy_k", 1, Range::NonNegative(), "K", "datasheet absolute accuracy"),
      Number("focal_length_mm", 1, Range::Positive(), "mm", "lens focal length"),
      Number("f_number", 1, Range::Positive(), "-", "lens f-number"),
      Number("pixel_pitch_um", 1, Range::Positive(), "um", "detector pitch"),
      Number("psf_sigma_px", 1, Range::NonNegative(), "px",
             "Gaussian blur beyond diffraction (defocus), 1 sigma; adds in quadrature to "
             "0.42 lambda N / pitch"),
      Number("vignetting", 1, Range::Closed(0, 1), "-", "relative signal loss in the corners"),
      Number("fpn_sigma_k", 1, Range::NonNegative(), "K",
             "per-pixel offset fixed-pattern noise after NUC, 1 sigma"),
      Number("fpn_row_col_sigma_k", 1, Range::NonNegative(), "K",
             "row and column offset fixed-pattern noise, 1 sigma each"),
      Number("fpn_gain_sigma", 1, Range{0, 0.5, true, false}, "-",
             "per-pixel relative gain residual after NUC, 1 sigma"),
      Number("time_constant_s", 1, Range::NonNegative(), "s", "microbolometer thermal time"),
      Integer("adc_bits", Range::Closed(1, 32), "bit", "ADC resolution"),
      Text("output_mode", {"radiometric", "relative"},
           "apparent temperature, or automatic gain/offset without absolute scale"),
      Number("range_k", 2, Range::Positive(), "K",
             "calibrated temperature range mapped onto the counts (lower, upper)"),
      Number("drift_k", 1, Range::NonNegative(), "K", "relative mode: slow offset drift amplitude"),
      Number("drift_period_s", 1, Range::Positive(), "s", "relative mode: period of the drift"),
      Number("agc_time_constant_s", 1, Range::NonNegative(), "s",
             "relative mode: smoothing of the automatic gain/offset"),
      Integer("samples_per_pixel", Range::Closed(1, 256), "-",
              "footprint rays of a supersampled pixel (a square number: n x n strata)"),
      Text("sampling", {"adaptive", "brute_force"},
           "adaptive: extra rays only where material, instance, depth or radiance changes"),
  };
}

std::string ArityText(int arity) {
  if (arity == 0) return "a list of numbers";
  if (arity == 1) return "a number";
  return "a list of " + std::to_string(arity) + " numbers";
}

// Checks numbers against a spec; `fail` throws with a message.
template <typename Fail>
void CheckNumbers(const ParameterSpec& spec, const std::vector<double>& v, const Fail& fail) {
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
}

template <typename Fail>
void CheckText(const ParameterSpec& spec, const std::string& text, const Fail& fail) {
  if (spec.choices.empty()) return;
  if (std::find(spec.choices.begin(), spec.choices.end(), text) != spec.choices.end()) return;
  std::string message =
      "must be one of " + core::JoinWords(spec.choices, " | ") + ", got '" + text + "'";
  const std::string nearest = core::NearestWord(text, spec.choices);
  if (!nearest.empty()) message += " (did you mean '" + nearest + "'?)";
  fail(message);
}

const ParameterSpec* FindSpec(const std::string& type, const std::string& key) {
  for (const ParameterSpec& s : SensorParameterSpecs(type)) {
    if (s.key == key) return &s;
  }
  return nullptr;
}

// Recomputes the fields derived from the camera keys.
void Derive(SensorPreset* p) {
  p->description = p->Text("description");
  const int w = static_cast<int>(p->Number("width_px"));
  const int h = static_cast<int>(p->Number("height_px"));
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

const std::vector<ParameterSpec>& SensorParameterSpecs(const std::string& type) {
  static const std::map<std::string, std::vector<ParameterSpec>> specs = [] {
    std::map<std::string, std::vector<ParameterSpec>> m;
    const std::vector<std::pair<std::string, std::vector<ParameterSpec>>> physics = {
        {"tof", TofSpecs()},
        {"structured_light", StructuredLightSpecs()},
        {"thermal", ThermalSpecs()}};
    for (const auto& [name, keys] : physics) {
      std::vector<ParameterSpec> all = CameraSpecs();
      all.insert(all.end(), keys.begin(), keys.end());
      m[name] = all;
    }
    return m;
  }();
  static const std::vector<ParameterSpec> none;
  const auto it = specs.find(type);
  return it == specs.end() ? none : it->second;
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
    auto fail = [&](const std::string& message) { child.Fail(message); };
    if (spec.kind == ParameterKind::kText) {
      value.text = child.As<std::string>();
      CheckText(spec, value.text, fail);
    } else if (spec.arity == 1) {
      value.numbers = {spec.kind == ParameterKind::kInteger
                           ? static_cast<double>(child.As<int64_t>())
                           : child.As<double>()};
      CheckNumbers(spec, value.numbers, fail);
    } else {
      if (!child.IsSequence()) fail("must be " + ArityText(spec.arity));
      value.numbers = child.As<std::vector<double>>();
      CheckNumbers(spec, value.numbers, fail);
    }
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
    std::string message = "unknown sensor model '" + model + "'";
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
      std::string message = who + ": '" + key + "' is not a parameter of this model";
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
      CheckText(*spec, v.text, fail);
    } else {
      if (value.is_text) fail("must be " + ArityText(spec->arity) + ", got '" + value.text + "'");
      v.numbers = value.numbers;
      CheckNumbers(*spec, v.numbers, fail);
    }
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
