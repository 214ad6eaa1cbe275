#include "scenes/world.h"

namespace tofir::scenes {

std::size_t World::TriangleCount() const {
  std::size_t n = 0;
  for (const StaticObject& s : statics) n += s.mesh.TriangleCount();
  for (const Actor& a : actors) {
    for (const ActorPart& p : a.parts) n += p.mesh.TriangleCount();
  }
  return n;
}

Bounds World::ComputeBounds() const {
  Bounds b;
  for (const StaticObject& s : statics) b.Extend(s.mesh.ComputeBounds());
  return b;
}

const Actor* World::FindActor(uint16_t instance_id) const {
  for (const Actor& a : actors) {
    if (a.instance_id == instance_id) return &a;
  }
  return nullptr;
}

}  // namespace tofir::scenes
