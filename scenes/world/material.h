// Materials carry what the sensors need (docs/architecture.md): NIR (850 nm) Lambertian
// reflectance, LWIR emissivity, a temperature model and a semantic class. They live in a named
// library (assets/materials.yaml) that scenarios refer to by name.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tofir::scenes {

// Semantic classes written into class images (uint8). Values are part of the dataset format.
enum class SemanticClass : uint8_t {
  kNone = 0,  // no hit (sky / beyond range)
  kRock = 1,
  kFloor = 2,
  kSupport = 3,
  kInfrastructure = 4,  // ducts, pipes, cables, bolts, mesh, rails
  kLamp = 5,
  kVehicle = 6,
  kMachine = 7,  // parked machinery
  kPerson = 8,
  kAccessory = 9,  // tripods, toolboxes, hard hats carried by people
  kFurniture = 10,
  kElectronics = 11,
  kWall = 12,
  kCeiling = 13,
  kWindow = 14,
  kDoor = 15,
  kPlant = 16,
  kHeater = 17,  // radiators, coffee machines
  kCalibrationTarget = 18,
  kOther = 19,
};
const char* SemanticClassName(SemanticClass c);
// Parses a class name ("rock", "person", ...); returns false when unknown.
bool ParseSemanticClass(const std::string& name, SemanticClass* out);
std::vector<std::string> SemanticClassNames();

// How a surface's temperature is decided.
enum class TemperatureSource : uint8_t {
  kFixed,     // temperature_K as given
  kAir,       // world air temperature + offset_K
  kRock,      // world rock temperature + offset_K
  kSkin,      // ~33-34 C, slightly dependent on air temperature
  kClothing,  // between skin and air by the clothing insulation
};

struct Material {
  std::string name;
  double reflectance_nir = 0.5;  // Lambertian albedo at 850 nm, [0, 1]
  double emissivity = 0.9;       // LWIR (7.5-13 um), [0, 1]
  double specularity_lwir = 0;   // fraction of the reflection that is mirror-like in LWIR
  TemperatureSource temperature_source = TemperatureSource::kAir;
  double temperature_K = 293.15;  // kFixed only
  double offset_K = 0;            // added to the source temperature
  double variation_K = 0;         // amplitude of spatial temperature noise
  double insulation = 0.5;        // kClothing: 0 = skin temperature, 1 = air temperature
  SemanticClass semantic_class = SemanticClass::kOther;
};

class MaterialLibrary {
 public:
  // Reads assets/materials.yaml with the strict reader (errors carry file:line:col).
  static MaterialLibrary LoadFile(const std::string& path);
  static MaterialLibrary LoadString(const std::string& text, const std::string& file_name);
  // The library shipped in assets/ (located through core/paths).
  static const MaterialLibrary& Default();

  // Index of a material by name; throws core::Error listing the known names when missing.
  int Id(const std::string& name) const;
  int Find(const std::string& name) const;  // -1 when missing
  int Add(const Material& m);               // returns its id; replaces a material of the same name
  const Material& operator[](int id) const { return materials_.at(id); }
  int size() const { return static_cast<int>(materials_.size()); }
  const std::vector<Material>& all() const { return materials_; }

 private:
  std::vector<Material> materials_;
};

}  // namespace tofir::scenes
