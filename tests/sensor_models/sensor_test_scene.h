// Scene pieces the sensor tests share: the camera at the origin, a world that does not move, and
// a rough rock-like wall for the tests of adaptive sampling. Analytic scenes are written inline
// as primitives YAML (tests/inline_world.h, tests/README.md); the rough wall is here because a
// displaced mesh is no primitives shape.
#pragma once

#include <cstdint>
#include <string>
#include <utility>

#include "core/math.h"
#include "scenes/world/world.h"

namespace tofir::testing {

// The camera at the world origin looking along +x (OpenCV axes: z forward = world x, x right =
// world -y, y down = world -z).
inline core::Transform CameraAtOrigin() {
  core::Transform X = core::Transform::Identity();
  X.linear() = core::R_BodyCamera();
  return X;
}

// A world whose actors never move (static scenes have none).
class NoMotion : public scenes::PoseSource {
 public:
  scenes::WorldPose PoseAt(double t) const override {
    scenes::WorldPose p;
    p.time_s = t;
    return p;
  }
};

// A rough rock-like wall: a mesh on a 5 cm grid in the plane x = distance, each vertex displaced
// along x by a keyed uniform in [-1, 1] cm (deterministic), covering the field of view.
inline void AddRoughWall(scenes::World* w, double distance, int material, uint16_t id) {
  scenes::StaticObject s;
  s.name = "rough" + std::to_string(id);
  const double step = 0.05, half = 4.0;
  const int n = static_cast<int>(2 * half / step) + 1;
  uint64_t state = 12345;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      state = state * 6364136223846793005ull + 1442695040888963407ull;
      const double dx = 0.01 * (2.0 * static_cast<double>(state >> 11) * 0x1.0p-53 - 1.0);
      s.mesh.vertices.emplace_back(static_cast<float>(distance + dx),
                                   static_cast<float>(-half + i * step),
                                   static_cast<float>(-half + j * step));
    }
  }
  for (int j = 0; j + 1 < n; ++j) {
    for (int i = 0; i + 1 < n; ++i) {
      const uint32_t a = j * n + i, b = a + 1, c = a + n, d = c + 1;
      s.mesh.triangles.push_back({a, c, b});
      s.mesh.triangles.push_back({b, c, d});
    }
  }
  s.material = material;
  s.instance_id = id;
  w->statics.push_back(std::move(s));
}

}  // namespace tofir::testing
