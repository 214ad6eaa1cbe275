#include "scenes/gltf/gltf_schema.h"

#include <algorithm>
#include <sstream>

#include "core/error.h"

namespace tofir::scenes::gltf {

[[noreturn]] void Fail(const std::string& file, const std::string& message) {
  throw core::Error(core::Location{file, 0, 0}, message);
}

// Long strings (data: URIs, tinygltf messages) cut for a one-line error.
std::string Clip(const std::string& s, std::size_t n) {
  std::string out = s.size() <= n ? s : s.substr(0, n) + "...";
  std::replace(out.begin(), out.end(), '\n', ' ');
  std::replace(out.begin(), out.end(), '\r', ' ');
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

// A number as printed by iostreams ("0", "1e-09", "310.15").
std::string Num(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

// tofir axes (x forward, y left, z up) to glTF axes (+Z front, +Y up, +X the asset's left):
// x_gltf = y, y_gltf = z, z_gltf = x. A proper rotation (a cyclic permutation of the axes).
core::Mat3 R_GltfTofir() {
  core::Mat3 R;
  R << 0, 1, 0,  //
      0, 0, 1,   //
      1, 0, 0;
  return R;
}

struct TemperatureSourceEntry {
  TemperatureSource source;
  const char* name;
};
constexpr TemperatureSourceEntry kTemperatureSources[] = {
    {TemperatureSource::kFixed, "fixed"},       {TemperatureSource::kAir, "air"},
    {TemperatureSource::kRock, "rock"},         {TemperatureSource::kSkin, "skin"},
    {TemperatureSource::kClothing, "clothing"},
};

const char* TemperatureSourceName(TemperatureSource source) {
  for (const auto& e : kTemperatureSources) {
    if (e.source == source) return e.name;
  }
  return "air";
}

bool ParseTemperatureSource(const std::string& name, TemperatureSource* out) {
  for (const auto& e : kTemperatureSources) {
    if (name == e.name) {
      *out = e.source;
      return true;
    }
  }
  return false;
}

const char* ActorKindName(ActorKind kind) {
  switch (kind) {
    case ActorKind::kPerson:
      return "person";
    case ActorKind::kVehicle:
      return "vehicle";
    case ActorKind::kProp:
      return "prop";
  }
  return "prop";
}

double Luminance(const core::Vec3& rgb) {
  return 0.2126 * rgb.x() + 0.7152 * rgb.y() + 0.0722 * rgb.z();
}

}  // namespace tofir::scenes::gltf
