// The MuJoCo model generated from inline scenarios (tests/inline_world.h), checked through
// MuJoCo's own API (mj_name2id and the compiled mjModel's fields): the exact shapes of a
// primitives world, the vehicle's bodies, masses and tyre friction as configured, one mocap body
// per person part, and the enclosure of the default tunnel.
#include "sim/sim_model.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <string>

#include "scenes/actors/vehicle.h"
#include "tests/inline_world.h"

namespace tofir::sim {
namespace {

using testing::InlineWorld;
using testing::WorldFromYaml;

// MuJoCo stores sizes as float-exact doubles from the XML's printed numbers: 1e-9 m covers the
// MJCF writer's decimal printing of the extents.
constexpr double kTol_m = 1e-9;

const char* const kPrimitives = R"(name: shapes
world:
  type: primitives
  objects:
    - {name: block, shape: box, size_m: [2, 1, 0.5], pose_m: [10, 3, 0.25]}
    - {name: ball, shape: sphere, size_m: [0.6, 0, 0], pose_m: [12, -3, 0.3]}
    - {name: post, shape: capsule, size_m: [0.2, 0, 1.4], pose_m: [14, 2, 0.7]}
people:
  - {name: walker, start_m: [8, -1, 0], waypoints_m: [[8, 1, 0]]}
  - {name: stander, start_m: [16, 0, 0], pose: standing}
vehicle:
  type: utility
  start_m: [1, 0, 0]
  friction: 0.45
rig:
  mount: vehicle
  sensors:
    - {name: tof, model: sr4000}
)";

int Id(const mjModel* m, mjtObj type, const std::string& name) {
  return mj_name2id(m, type, name.c_str());
}

TEST(SimModel, PrimitivesAreTheirExactShapes) {
  const InlineWorld w = WorldFromYaml(kPrimitives);
  const SimModel sim = BuildSimModel(w.world, w.scenario);
  const mjModel* m = sim.model.get();
  ASSERT_NE(m, nullptr);
  // MuJoCo sizes: box half extents, sphere radius, capsule radius and half length of its
  // cylinder (total length minus the two caps).
  const int block = Id(m, mjOBJ_GEOM, "block");
  ASSERT_GE(block, 0);
  EXPECT_EQ(m->geom_type[block], mjGEOM_BOX);
  EXPECT_NEAR(m->geom_size[3 * block + 0], 1.0, kTol_m);
  EXPECT_NEAR(m->geom_size[3 * block + 1], 0.5, kTol_m);
  EXPECT_NEAR(m->geom_size[3 * block + 2], 0.25, kTol_m);
  EXPECT_NEAR(m->geom_pos[3 * block + 0], 10.0, kTol_m);
  EXPECT_NEAR(m->geom_pos[3 * block + 1], 3.0, kTol_m);
  const int ball = Id(m, mjOBJ_GEOM, "ball");
  ASSERT_GE(ball, 0);
  EXPECT_EQ(m->geom_type[ball], mjGEOM_SPHERE);
  EXPECT_NEAR(m->geom_size[3 * ball], 0.3, kTol_m);
  const int post = Id(m, mjOBJ_GEOM, "post");
  ASSERT_GE(post, 0);
  EXPECT_EQ(m->geom_type[post], mjGEOM_CAPSULE);
  EXPECT_NEAR(m->geom_size[3 * post + 0], 0.1, kTol_m);
  EXPECT_NEAR(m->geom_size[3 * post + 1], 0.6, kTol_m);
  // Statics belong to the world body and collide as statics (contype 1, conaffinity 0).
  for (int g : {block, ball, post}) {
    EXPECT_EQ(m->geom_bodyid[g], 0);
    EXPECT_EQ(m->geom_contype[g], 1);
    EXPECT_EQ(m->geom_conaffinity[g], 0);
  }
  EXPECT_EQ(sim.ground_geom, Id(m, mjOBJ_GEOM, "ground"));
  EXPECT_EQ(m->geom_type[sim.ground_geom], mjGEOM_PLANE);
}

TEST(SimModel, VehicleBodiesMassesAndFrictionAsConfigured) {
  const InlineWorld w = WorldFromYaml(kPrimitives);
  const SimModel sim = BuildSimModel(w.world, w.scenario);
  const mjModel* m = sim.model.get();
  const VehicleMass mass = VehicleMassOf(scenes::VehicleType::kUtility);
  // The chassis: a free joint at the configured start.
  ASSERT_EQ(sim.chassis_body, Id(m, mjOBJ_BODY, "vehicle"));
  ASSERT_GE(sim.chassis_body, 1);
  EXPECT_EQ(m->jnt_type[m->body_jntadr[sim.chassis_body]], mjJNT_FREE);
  EXPECT_NEAR(m->body_pos[3 * sim.chassis_body], 1.0, kTol_m);
  // Masses as the table: MuJoCo's own subtree mass of the chassis is the vehicle's total.
  const int wheels = static_cast<int>(sim.vehicle.wheels.size());
  ASSERT_EQ(wheels, 4);
  EXPECT_NEAR(m->body_subtreemass[sim.chassis_body], mass.total_kg, 1e-9 * mass.total_kg);
  EXPECT_NEAR(sim.mass_kg, mass.total_kg, 1e-9 * mass.total_kg);
  EXPECT_NEAR(m->body_mass[sim.chassis_body], mass.total_kg - wheels * mass.wheel_kg,
              1e-9 * mass.total_kg);
  // Each wheel: a body with a hinge about its axle, the wheel mass, a tyre with the friction.
  ASSERT_EQ(sim.wheel_body.size(), 4u);
  for (int body : sim.wheel_body) {
    EXPECT_EQ(m->body_parentid[body], sim.chassis_body);
    EXPECT_NEAR(m->body_mass[body], mass.wheel_kg, 1e-9 * mass.wheel_kg);
    EXPECT_EQ(m->jnt_type[m->body_jntadr[body]], mjJNT_HINGE);
    ASSERT_EQ(m->body_geomnum[body], 1);
    const int tyre = m->body_geomadr[body];
    EXPECT_EQ(m->geom_type[tyre], mjGEOM_CYLINDER);
    EXPECT_NEAR(m->geom_size[3 * tyre], sim.vehicle.wheel_radius_m, kTol_m);
    EXPECT_DOUBLE_EQ(m->geom_friction[3 * tyre], 0.45);
  }
  // The ground carries the same sliding friction; the cone is elliptic.
  EXPECT_DOUBLE_EQ(m->geom_friction[3 * sim.ground_geom], 0.45);
  EXPECT_EQ(m->opt.cone, mjCONE_ELLIPTIC);
  EXPECT_DOUBLE_EQ(m->opt.timestep, 0.002);
  // The rig (mount: vehicle) as a camera on the chassis.
  ASSERT_EQ(sim.rig_camera, Id(m, mjOBJ_CAMERA, "rig"));
  EXPECT_EQ(m->cam_bodyid[sim.rig_camera], sim.chassis_body);
}

TEST(SimModel, PeopleAreMocapBodiesWhoseContactsOnlyDetect) {
  const InlineWorld w = WorldFromYaml(kPrimitives);
  const SimModel sim = BuildSimModel(w.world, w.scenario);
  const mjModel* m = sim.model.get();
  int parts = 0, people = 0;
  for (std::size_t a = 0; a < w.world.actors.size(); ++a) {
    const scenes::Actor& actor = w.world.actors[a];
    if (actor.kind != scenes::ActorKind::kPerson) {
      EXPECT_TRUE(sim.part_mocap[a].empty());
      continue;
    }
    ++people;
    ASSERT_EQ(sim.part_mocap[a].size(), actor.parts.size());
    for (std::size_t p = 0; p < actor.parts.size(); ++p) {
      const int body = Id(m, mjOBJ_BODY, "person_" + actor.name + "_" + actor.parts[p].name);
      ASSERT_GE(body, 0) << actor.name << " " << actor.parts[p].name;
      EXPECT_EQ(m->body_mocapid[body], sim.part_mocap[a][p]);
      EXPECT_EQ(m->body_parentid[body], 0);
      ASSERT_EQ(m->body_geomnum[body], 1);
      const int g = m->body_geomadr[body];
      EXPECT_EQ(m->geom_type[g], mjGEOM_CAPSULE);
      EXPECT_EQ(m->geom_contype[g], 4);
      EXPECT_EQ(m->geom_conaffinity[g], 2);
      // Detected, never acting: a contact acts only within margin - gap, here negative.
      EXPECT_GT(m->geom_gap[g], m->geom_margin[g]);
      EXPECT_EQ(sim.geom_person_actor[g], static_cast<int>(a));
      ++parts;
    }
  }
  EXPECT_EQ(people, 2);
  EXPECT_EQ(m->nmocap, parts);
}

TEST(SimModel, DefaultTunnelIsEnclosedByWallsAndRoof) {
  // The default mine_tunnel (120 x 5 x 4 m), its rock mesh coarse: the enclosure does not depend
  // on it.
  const InlineWorld w = WorldFromYaml(
      "name: tunnel\nworld:\n  type: mine_tunnel\n  mesh_resolution_m: 0.5\n"
      "vehicle:\n  type: lhd\n  start_m: [5, 0, 0]\n");
  const SimModel sim = BuildSimModel(w.world, w.scenario);
  const mjModel* m = sim.model.get();
  const double length = 120, width = 5, height = 4, t = 1;
  // Inner faces of the side walls at y = +-width / 2, of the end walls at x = 0 and x = length,
  // of the roof at z = height.
  const int left = Id(m, mjOBJ_GEOM, "wall_left"), right = Id(m, mjOBJ_GEOM, "wall_right");
  ASSERT_GE(left, 0);
  ASSERT_GE(right, 0);
  EXPECT_NEAR(m->geom_pos[3 * left + 1] - m->geom_size[3 * left + 1], 0.5 * width, kTol_m);
  EXPECT_NEAR(m->geom_pos[3 * right + 1] + m->geom_size[3 * right + 1], -0.5 * width, kTol_m);
  const int start = Id(m, mjOBJ_GEOM, "wall_start"), end = Id(m, mjOBJ_GEOM, "wall_end");
  ASSERT_GE(start, 0);
  ASSERT_GE(end, 0);
  EXPECT_NEAR(m->geom_pos[3 * start] + m->geom_size[3 * start], 0.0, kTol_m);
  EXPECT_NEAR(m->geom_pos[3 * end] - m->geom_size[3 * end], length, kTol_m);
  const int roof = Id(m, mjOBJ_GEOM, "roof");
  ASSERT_GE(roof, 0);
  EXPECT_NEAR(m->geom_pos[3 * roof + 2] - m->geom_size[3 * roof + 2], height, kTol_m);
  EXPECT_NEAR(2 * m->geom_size[3 * roof + 2], t, kTol_m);
  EXPECT_EQ(m->geom_group[roof], sim.roof_group);
  // The lhd with its mass, and no camera (the default rig appended by WorldFromYaml is
  // world-mounted).
  EXPECT_NEAR(m->body_subtreemass[sim.chassis_body],
              VehicleMassOf(scenes::VehicleType::kLhd).total_kg, 1e-6);
  EXPECT_EQ(sim.rig_camera, -1);
  // The friction of the default vehicle config.
  EXPECT_DOUBLE_EQ(m->geom_friction[3 * sim.ground_geom], core::VehicleConfig().friction);
  // The model steps: MuJoCo accepts it and the vehicle settles on its wheels.
  mjData* d = mj_makeData(m);
  for (int i = 0; i < 50; ++i) mj_step(m, d);
  EXPECT_NEAR(d->qpos[sim.chassis_qpos + 2], 0.0, 0.05);
  mj_deleteData(d);
}

}  // namespace
}  // namespace tofir::sim
