// Helpers for the scenes tests: hashing a world's geometry bit for bit, finding objects.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>

#include "core/rng.h"
#include "scenes/world/world.h"

namespace tofir::scenes::testing {

// A hash of every static object's name, material, instance id, vertex bits and indices, in
// order: equal hashes mean bit-identical static geometry (up to 64-bit collisions).
inline uint64_t HashStatics(const World& world) {
  uint64_t h = 0x1234;
  auto mix = [&](uint64_t v) { h = core::Mix64(h ^ v); };
  for (const StaticObject& s : world.statics) {
    for (char c : s.name) mix(static_cast<uint64_t>(c));
    mix(static_cast<uint64_t>(s.material));
    mix(s.instance_id);
    for (const core::Vec3f& v : s.mesh.vertices) {
      for (int k = 0; k < 3; ++k) {
        uint32_t bits;
        std::memcpy(&bits, &v[k], sizeof(bits));
        mix(bits);
      }
    }
    for (const auto& t : s.mesh.triangles)
      mix((uint64_t{t[0]} << 42) ^ (uint64_t{t[1]} << 21) ^ t[2]);
  }
  return h;
}

inline const StaticObject* FindStatic(const World& world, const std::string& name) {
  for (const StaticObject& s : world.statics) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

inline int CountPrefix(const World& world, const std::string& prefix) {
  int n = 0;
  for (const StaticObject& s : world.statics) n += s.name.rfind(prefix, 0) == 0 ? 1 : 0;
  return n;
}

// Every triangle index in range and every vertex finite.
inline bool MeshValid(const TriangleMesh& m) {
  for (const core::Vec3f& v : m.vertices) {
    if (!v.allFinite()) return false;
  }
  for (const auto& t : m.triangles) {
    for (uint32_t i : t) {
      if (i >= m.vertices.size()) return false;
    }
  }
  return true;
}

}  // namespace tofir::scenes::testing
