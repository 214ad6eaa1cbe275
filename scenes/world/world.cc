#include "scenes/world/world.h"

#include <cmath>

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

double NirLamp::IntensityTowards(const core::Vec3& d) const {
  const double c = axis.dot(d);
  return c > 0 ? intensity_w_sr * std::pow(c, cos_exponent) : 0.0;
}

std::vector<NirLamp> LampsAt(const World& world, const WorldPose& pose) {
  std::vector<NirLamp> lamps = world.lamps;
  for (std::size_t a = 0; a < world.actors.size(); ++a) {
    const Actor& actor = world.actors[a];
    for (std::size_t i = 0; i < actor.lamps.size(); ++i) {
      const core::Transform& X_WP = pose.X_WP.at(a).at(actor.lamp_parts[i]);
      NirLamp lamp = actor.lamps[i];
      lamp.position_m = X_WP * lamp.position_m;
      lamp.axis = (X_WP.linear() * lamp.axis).normalized();
      lamps.push_back(lamp);
    }
  }
  return lamps;
}

}  // namespace tofir::scenes
