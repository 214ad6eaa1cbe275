#include "scenes/world/material.h"

#include <array>
#include <utility>

#include "core/config_reader.h"
#include "core/error.h"
#include "core/math.h"
#include "core/message_text.h"
#include "core/paths.h"

namespace tofir::scenes {
namespace {

// Names of SemanticClass values, indexed by the enum value (the dataset format).
constexpr std::array<const char*, 20> kClassNames = {
    "none",    "rock",   "floor",     "support",   "infrastructure",     "lamp", "vehicle",
    "machine", "person", "accessory", "furniture", "electronics",        "wall", "ceiling",
    "window",  "door",   "plant",     "heater",    "calibration_target", "other"};

const std::vector<std::string> kTemperatureSources = {"fixed", "air", "rock", "skin", "clothing"};

TemperatureSource ParseTemperatureSource(const std::string& s) {
  if (s == "fixed") return TemperatureSource::kFixed;
  if (s == "air") return TemperatureSource::kAir;
  if (s == "rock") return TemperatureSource::kRock;
  if (s == "skin") return TemperatureSource::kSkin;
  return TemperatureSource::kClothing;
}

// One entry of the `materials` list. Required: name, class, reflectance_nir, emissivity,
// temperature. temperature_c is required for (and only allowed with) `temperature: fixed`;
// insulation only with `temperature: clothing`.
Material ReadMaterial(const core::ConfigNode& node) {
  if (!node.IsMap()) node.Fail("must be a map with name, class, reflectance_nir, ...");
  // Unknown keys first: a misspelt key then reads "did you mean ..." rather than "... is
  // required" for the key it was meant to be.
  for (const char* key :
       {"name", "class", "reflectance_nir", "emissivity", "specularity_lwir", "temperature",
        "temperature_c", "offset_K", "variation_K", "insulation"}) {
    node.Has(key);
  }
  node.Finish();
  Material m;
  m.name = node.Get<std::string>("name");
  if (m.name.empty()) node.FailKey("name", "must not be empty");
  if (m.name.find('#') != std::string::npos) {
    node.FailKey("name", "must not contain '#' (reserved for derived materials)");
  }
  const std::string class_name = node.Get<std::string>("class");
  if (!ParseSemanticClass(class_name, &m.semantic_class)) {
    std::string message = "must be a semantic class, got " + core::Quoted(class_name);
    const std::string nearest = core::NearestWord(class_name, SemanticClassNames());
    if (!nearest.empty()) message += " (did you mean '" + nearest + "'?)";
    message += "; allowed:";
    for (const auto& c : SemanticClassNames()) message += " " + c;
    node.FailKey("class", message);
  }
  m.reflectance_nir = node.GetDouble("reflectance_nir", core::Range::Closed(0, 1));
  m.emissivity = node.GetDouble("emissivity", core::Range::Closed(0, 1));
  m.specularity_lwir = node.GetDouble("specularity_lwir", 0.0, core::Range::Closed(0, 1));
  if (!node.Has("temperature")) node.FailKey("temperature", "is required");
  const std::string source = node.GetEnum("temperature", "air", kTemperatureSources);
  m.temperature_source = ParseTemperatureSource(source);
  if (m.temperature_source == TemperatureSource::kFixed) {
    if (!node.Has("temperature_c")) {
      node.FailKey("temperature_c", "is required with temperature: fixed");
    }
    m.temperature_K =
        core::CelsiusToKelvin(node.GetDouble("temperature_c", core::Range::Closed(-100, 2000)));
  } else if (node.Has("temperature_c")) {
    node.FailKey("temperature_c", "is only allowed with temperature: fixed (this material uses '" +
                                      source + "'; use offset_K instead)");
  }
  m.offset_K = node.GetDouble("offset_K", 0.0, core::Range::Closed(-100, 1000));
  m.variation_K = node.GetDouble("variation_K", 0.0, core::Range::Closed(0, 100));
  if (m.temperature_source == TemperatureSource::kClothing) {
    m.insulation = node.GetDouble("insulation", core::Range::Closed(0, 1));
  } else if (node.Has("insulation")) {
    node.FailKey("insulation", "is only allowed with temperature: clothing");
  }
  return m;
}

MaterialLibrary ReadLibrary(const core::ConfigNode& root) {
  if (!root.IsMap()) root.Fail("must be a map with a 'materials' list");
  const core::ConfigNode list = root.Child("materials");
  root.Finish();
  MaterialLibrary library;
  for (const core::ConfigNode& item : list.Items()) {
    const Material m = ReadMaterial(item);
    if (library.Find(m.name) >= 0) {
      item.FailKey("name", "'" + m.name + "' is given twice");
    }
    library.Add(m);
  }
  if (library.size() == 0) list.Fail("must hold at least one material");
  return library;
}

}  // namespace

const char* SemanticClassName(SemanticClass c) {
  const auto i = static_cast<std::size_t>(c);
  return i < kClassNames.size() ? kClassNames[i] : "other";
}

bool ParseSemanticClass(const std::string& name, SemanticClass* out) {
  for (std::size_t i = 0; i < kClassNames.size(); ++i) {
    if (name == kClassNames[i]) {
      *out = static_cast<SemanticClass>(i);
      return true;
    }
  }
  return false;
}

std::vector<std::string> SemanticClassNames() {
  return std::vector<std::string>(kClassNames.begin(), kClassNames.end());
}

MaterialLibrary MaterialLibrary::LoadFile(const std::string& path) {
  return ReadLibrary(core::ConfigNode::LoadFile(path));
}

MaterialLibrary MaterialLibrary::LoadString(const std::string& text, const std::string& file_name) {
  return ReadLibrary(core::ConfigNode::LoadString(text, file_name));
}

const MaterialLibrary& MaterialLibrary::Default() {
  // Loaded once, thread-safely (C++11 static initialisation); a failed load throws and is
  // retried on the next call.
  static const MaterialLibrary library = LoadFile(core::AssetPath("materials.yaml"));
  return library;
}

int MaterialLibrary::Find(const std::string& name) const {
  for (std::size_t i = 0; i < materials_.size(); ++i) {
    if (materials_[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

int MaterialLibrary::Id(const std::string& name) const {
  const int id = Find(name);
  if (id >= 0) return id;
  std::vector<std::string> names;
  for (const Material& m : materials_) names.push_back(m.name);
  std::string message = "unknown material " + core::Quoted(name);
  const std::string nearest = core::NearestWord(name, names);
  if (!nearest.empty()) message += " (did you mean '" + nearest + "'?)";
  message += "; known:";
  for (const auto& n : names) message += " " + n;
  throw core::Error(message);
}

int MaterialLibrary::Add(const Material& m) {
  const int existing = Find(m.name);
  if (existing >= 0) {
    materials_[existing] = m;
    return existing;
  }
  materials_.push_back(m);
  return static_cast<int>(materials_.size()) - 1;
}

}  // namespace tofir::scenes
