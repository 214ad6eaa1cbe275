// What the glTF exporter and importer share (internal to scenes/gltf/): the glTF constants they
// use, the tofir `extras` of a material (gltf_io.h has the table), the axis map between tofir and
// glTF, and the one-line errors both throw.
#pragma once

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "core/math.h"
#include "scenes/world/material.h"
#include "scenes/world/world.h"

namespace tofir::scenes::gltf {

// Insertion-ordered, so that an exported file lists its keys in the order they are set.
using Json = nlohmann::ordered_json;

// glTF constants (glTF 2.0 spec, 5.1 and 3.7.2).
constexpr int kModeTriangles = 4;
constexpr int kTargetArrayBuffer = 34962;
constexpr int kTargetElementArrayBuffer = 34963;
constexpr int kByte = 5120;
constexpr int kUnsignedByte = 5121;
constexpr int kShort = 5122;
constexpr int kUnsignedShort = 5123;
constexpr int kUnsignedInt = 5125;
constexpr int kFloat = 5126;
constexpr uint32_t kGlbMagic = 0x46546C67;      // "glTF"
constexpr uint32_t kGlbChunkJson = 0x4E4F534A;  // "JSON"
constexpr uint32_t kGlbChunkBin = 0x004E4942;   // "BIN\0"

// Deepest JSON nesting accepted on import: tinygltf turns extras into Values recursively.
constexpr int kMaxJsonDepth = 64;

// Throws core::Error naming the file.
[[noreturn]] void Fail(const std::string& file, const std::string& message);

// Long strings (data: URIs, tinygltf messages) cut for a one-line error.
std::string Clip(const std::string& s, std::size_t n = 120);

// A number as printed by iostreams ("0", "1e-09", "310.15").
std::string Num(double x);

// tofir axes (x forward, y left, z up) to glTF axes (+Z front, +Y up, +X the asset's left):
// x_gltf = y, y_gltf = z, z_gltf = x. A proper rotation (a cyclic permutation of the axes).
core::Mat3 R_GltfTofir();

// Rec. 709 luminance of a linear RGB colour.
double Luminance(const core::Vec3& rgb);

// Names of enum values in material and node extras.
const char* TemperatureSourceName(TemperatureSource source);
bool ParseTemperatureSource(const std::string& name, TemperatureSource* out);
const char* ActorKindName(ActorKind kind);

// Numeric extras keys with their allowed closed ranges and the Material member they fill.
struct NumericKey {
  const char* key;
  double lo, hi;
  double Material::*member;
};
inline constexpr NumericKey kNumericKeys[] = {
    {"reflectance_nir", 0, 1, &Material::reflectance_nir},
    {"emissivity", 0, 1, &Material::emissivity},
    {"specularity_lwir", 0, 1, &Material::specularity_lwir},
    {"temperature_K", 1e-9, 10000, &Material::temperature_K},
    {"offset_K", -1000, 1000, &Material::offset_K},
    {"variation_K", 0, 1000, &Material::variation_K},
    {"insulation", 0, 1, &Material::insulation},
};

}  // namespace tofir::scenes::gltf
