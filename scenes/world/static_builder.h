// Adding static objects to a World from a generator: names, materials by name, and instance ids
// 1..999 handed out in call order (so the same generator calls give the same ids).
#pragma once

#include <cstdint>
#include <string>
#include <utility>

#include "core/error.h"
#include "scenes/world/world.h"

namespace tofir::scenes {

class StaticBuilder {
 public:
  // `where` locates the world config in errors (too many objects, unknown material).
  StaticBuilder(World* world, core::Location where) : world_(world), where_(std::move(where)) {
    for (const StaticObject& s : world->statics) {
      if (s.instance_id >= next_id_) next_id_ = static_cast<uint16_t>(s.instance_id + 1);
    }
  }

  // A fresh instance id; several objects of one thing (a machine's body, engine and tyres) may
  // share one.
  uint16_t NewId(const std::string& what) {
    if (next_id_ > 999) {
      throw core::Error(where_, "the world needs more than 999 static objects (at " + what +
                                    "); use fewer or larger spacings");
    }
    return next_id_++;
  }

  // Adds an object; empty meshes are skipped. Returns its index in world->statics or -1.
  int Add(const std::string& name, TriangleMesh mesh, const std::string& material,
          uint16_t instance_id) {
    if (mesh.triangles.empty()) return -1;
    int id = world_->materials.Find(material);
    if (id < 0) {
      try {
        id = world_->materials.Id(material);
      } catch (const core::Error& e) {
        throw core::Error(where_, e.message());
      }
    }
    StaticObject s;
    s.name = name;
    s.mesh = std::move(mesh);
    s.material = id;
    s.instance_id = instance_id;
    world_->statics.push_back(std::move(s));
    return static_cast<int>(world_->statics.size()) - 1;
  }
  // An object with an instance id of its own.
  int Add(const std::string& name, TriangleMesh mesh, const std::string& material) {
    if (mesh.triangles.empty()) return -1;
    return Add(name, std::move(mesh), material, NewId(name));
  }

 private:
  World* world_;
  core::Location where_;
  uint16_t next_id_ = 1;
};

}  // namespace tofir::scenes
