// The World: everything the sensors can see (docs/architecture.md). Static geometry is fixed in
// the world frame; actors (people, the vehicle, carried props) are sets of rigid parts whose
// poses change with time and come from a PoseSource (scripted here, MuJoCo in sim/).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/math.h"
#include "core/scenario.h"
#include "scenes/world/material.h"
#include "scenes/world/mesh.h"

namespace tofir::scenes {

// Instance ids written into instance images (uint16): 0 = no hit, 1..999 static objects,
// kFirstActorInstance and up actors (people, vehicle, props) in scenario order.
constexpr uint16_t kNoInstance = 0;
constexpr uint16_t kFirstActorInstance = 1000;

// A piece of static geometry with one material.
struct StaticObject {
  std::string name;
  TriangleMesh mesh;         // world frame
  int material = 0;          // index into World::materials
  uint16_t instance_id = 0;  // 1..999; the objects of one thing with several materials (a
                             // lamp's glass and housing, a parked machine) share one
};

// A lamp as a point source in the near-infrared band of the active cameras (the SR4000's
// 850 nm filter): unmodulated light that raises the ToF offset (and its shot noise) where it
// falls. Radiant intensity I(theta) = intensity_w_sr * cos^m(theta) about `axis`, zero behind.
struct NirLamp {
  core::Vec3 position_m = core::Vec3::Zero();  // in the world, or in the part frame of its part
  core::Vec3 axis = -core::Vec3::UnitZ();      // unit main direction
  double intensity_w_sr = 0;                   // in-band radiant intensity on the axis
  double cos_exponent = 1;                     // m: 1 Lambertian emitter; larger is a narrower beam
  // In-band intensity towards a unit direction `d` away from the lamp.
  double IntensityTowards(const core::Vec3& d) const;
};

// One rigid part of an actor; its mesh is in the part's own frame.
struct ActorPart {
  std::string name;  // e.g. "torso", "upper_arm_l", "tripod"
  TriangleMesh mesh;
  int material = 0;
};

enum class ActorKind : uint8_t { kPerson, kVehicle, kProp };

struct Actor {
  std::string name;
  ActorKind kind = ActorKind::kPerson;
  uint16_t instance_id = kFirstActorInstance;
  std::vector<ActorPart> parts;
  // Index into World::people or -1 (the scenario entry this actor came from).
  int person_index = -1;
  // Lamps the actor carries (a cap lamp), each in the frame of parts[lamp_parts[i]].
  std::vector<NirLamp> lamps;
  std::vector<int> lamp_parts;
};

// Pose of every part of every actor at one instant, in the world frame.
struct WorldPose {
  double time_s = 0;
  std::vector<std::vector<core::Transform>> X_WP;  // [actor][part]
  std::vector<core::Transform> X_WA;  // [actor] body frame: on the floor, x forward, z up
  core::Transform X_WV = core::Transform::Identity();  // vehicle body in world (when present)
};

struct World {
  std::string type;  // mine_tunnel | office | primitives
  uint64_t seed = 0;
  MaterialLibrary materials;
  std::vector<StaticObject> statics;
  std::vector<Actor> actors;
  std::vector<NirLamp> lamps;  // static lamps (world frame); actor lamps are on their parts
  double air_temperature_K = 297.15;
  double rock_temperature_K = 297.15;
  int vehicle_actor = -1;  // index into actors, or -1
  // The vehicle model's natural rig mount point (front edge of the cab roof; vehicle frame), for
  // placing a rig. It is not applied by the rig: the scenario's rig.pose_m is already in the
  // vehicle frame (sensor_models/rig/rig.h).
  core::Transform X_VMount = core::Transform::Identity();

  std::size_t TriangleCount() const;
  Bounds ComputeBounds() const;  // of the static geometry (actor parts depend on the pose)
  // The actor with this instance id, or nullptr.
  const Actor* FindActor(uint16_t instance_id) const;
};

// Every lamp of the world in the world frame at a pose: the static ones, then the actors'.
std::vector<NirLamp> LampsAt(const World& world, const WorldPose& pose);

// Answers "where is every part at time t". Implementations: ScriptedMotion (kinematic, from the
// scenario), and later sim::PoseTrack (recorded MuJoCo steps).
class PoseSource {
 public:
  virtual ~PoseSource() = default;
  virtual WorldPose PoseAt(double time_s) const = 0;
};

}  // namespace tofir::scenes
