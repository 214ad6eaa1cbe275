// The MuJoCo model generated from a World and its scenario (docs/architecture.md):
//
// - ground: a plane at z = 0 (the rendered floor's ruts are not modelled);
// - static collision proxies: the enclosure of a mine_tunnel or office (side walls, end walls and
//   roof as boxes around length_m x width_m x height_m; cubby openings are closed), one box per
//   connected piece of every other static object that is not rock, floor, wall, ceiling, window
//   or infrastructure (supports, machines, muck piles, furniture; pieces under 10 cm are left
//   out), and the exact shapes of a primitives world;
// - the vehicle: a chassis with a free joint, the mass and centre of mass of its type, one box
//   per rendered part, and a wheel body per wheel (cylinder, hinge about its axle) whose tyres
//   touch the ground with Coulomb friction `vehicle.friction` (elliptic cone, so sliding friction
//   is mu N in every direction); the rig as a site and a camera on the chassis;
// - people: one mocap (kinematic) body per rendered part, with a capsule fitted to the part's
//   bounding box (along its longest axis). Their contacts with the vehicle are detected but never
//   act (gap > margin): a person does not push a ten-tonne vehicle, and ground-truth collisions
//   must not change the physics.
//
//   vehicle type  | mass kg | wheel mass kg | centre of mass height
//   lhd           | 11000   | 250           | 0.9 m
//   utility       | 3500    | 60            | 0.8 m
//   office_robot  | 40      | 1             | 0.3 m
//
//   A two-wheeled vehicle (office_robot) has its centre of mass half way between its axle and a
//   frictionless front caster, and a second caster under the rear 1 cm clear of the ground.
//   The chassis boxes collide 2 cm above the bottom of the rendered parts where those reach the
//   ground, so that they touch the ground only if the vehicle tips.
//
// Collision bits (contype / conaffinity): ground 8 / 0, statics 1 / 0, vehicle body 2 / 13,
// wheels 2 / 13, casters 2 / 8 (frictionless: condim 1, priority 1 over the ground), people
// 4 / 2: the vehicle's boxes and wheels touch the ground, statics and people; people touch only
// the vehicle (their contacts only detected, see above).
#pragma once

#include <string>
#include <vector>

#include "core/math.h"
#include "core/scenario.h"
#include "scenes/actors/vehicle.h"
#include "scenes/world/world.h"
#include "sim/mjcf_writer.h"

namespace tofir::sim {

// An oriented box in a body frame (full extents).
struct ProxyBox {
  core::Transform X_BB = core::Transform::Identity();
  core::Vec3 size_m = core::Vec3::Zero();
};

// A capsule between two points of a part frame.
struct ProxyCapsule {
  core::Vec3 p0 = core::Vec3::Zero(), p1 = core::Vec3::Zero();
  double radius_m = 0;
};

struct SimModelOptions {
  double timestep_s = 0.002;
};

// Vehicle constants of a type (the table above).
struct VehicleMass {
  double total_kg = 0, wheel_kg = 0, com_height_m = 0;
};
VehicleMass VehicleMassOf(scenes::VehicleType type);

struct SimModel {
  std::string xml;  // the MJCF document
  ModelPtr model;

  // The vehicle (chassis_body < 0 without one).
  int chassis_body = -1;
  int chassis_qpos = -1, chassis_dof = -1;  // free joint addresses
  scenes::VehicleModel vehicle;             // the rendered model (parts, rest poses, wheels)
  std::vector<int> wheel_body, wheel_qpos, wheel_dof;  // per vehicle.wheels entry
  double mass_kg = 0;                                  // total, wheels included
  double wheel_inertia_kgm2 = 0;                       // of one wheel about its axle (as compiled)
  std::vector<ProxyBox> vehicle_boxes;  // chassis boxes and wheel boxes, vehicle frame
  int rig_camera = -1;                  // MuJoCo camera at the rig (vehicle mount), or -1

  // People: per world actor, the mocap index of each part (empty for other actors).
  std::vector<std::vector<int>> part_mocap;
  std::vector<std::vector<ProxyCapsule>> part_capsule;  // [actor][part], part frame
  std::vector<int> geom_person_actor;  // per geom: the person actor it belongs to, or -1
  std::vector<bool> geom_vehicle;      // per geom: part of the vehicle

  int ground_geom = -1;
  int roof_group = 3;  // the enclosure's roof (hidden in views from above)
};

// Builds and compiles the model. The world must be the one BuildWorld made from the scenario.
SimModel BuildSimModel(const scenes::World& world, const core::Scenario& scenario,
                       const SimModelOptions& options = {});

// The capsule that stands in for a part: along the longest axis of its mesh's bounding box,
// radius half the larger of the other two extents.
ProxyCapsule FitCapsule(const scenes::TriangleMesh& mesh);

// Writes the people's part poses of `pose` into the mocap bodies of `d` (SimModel::part_mocap).
void SetMocapPoses(const SimModel& model, const scenes::WorldPose& pose, mjData* d);

}  // namespace tofir::sim
