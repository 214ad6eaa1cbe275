// BuildWorld and the generator registry, the vehicles, and scripted motion: people follow their
// waypoints at their speed (positions against the closed form), gait phase follows distance,
// the vehicle drives along its heading.
#include "scenes/world/world_builder.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "core/error.h"
#include "scenes/actors/person.h"
#include "scenes/actors/scripted_motion.h"
#include "scenes/actors/vehicle.h"
#include "scenes/generators/mine_tunnel.h"
#include "scenes/generators/office.h"
#include "scenes/generators/primitives_world.h"
#include "tests/scenes/scene_test_util.h"

namespace tofir::scenes {
namespace {

using core::Transform;
using core::Vec3;

core::Scenario PrimitivesScenario() {
  core::Scenario s;
  s.seed = 4;
  s.world.type = "primitives";
  s.world.air_temperature_c = 21;
  PrimitivesConfig world;
  PrimitiveObjectConfig floor;
  floor.name = "floor";
  floor.shape = "plane";
  floor.size_m = Vec3(40, 40, 0);
  world.objects.push_back(floor);
  s.world.generator_config = world;
  core::PersonConfig walker;
  walker.name = "walker";
  walker.start_m = Vec3(0, 0, 0.7);  // z is ignored: feet on the floor
  walker.waypoints_m = {Vec3(3, 0, 0), Vec3(3, 4, 0)};
  walker.speed_mps = 1.0;
  walker.start_time_s = 2.0;
  walker.pose = "standing";
  walker.heading_deg = 45;
  walker.height_m = 1.7;
  s.people.push_back(walker);
  core::PersonConfig sitter;
  sitter.start_m = Vec3(-2, 1, 0);
  sitter.pose = "sitting";
  sitter.heading_deg = -90;
  sitter.carrying = "toolbox";
  s.people.push_back(sitter);
  core::VehicleConfig v;
  v.type = "lhd";
  v.start_m = Vec3(5, 1, 0);
  v.heading_deg = 30;
  v.speed_mps = 2.0;
  s.vehicle = v;
  return s;
}

TEST(WorldBuilder, ActorsInScenarioOrderWithInstanceIds) {
  const core::Scenario s = PrimitivesScenario();
  const World w = BuildWorld(s, MaterialLibrary::Default());
  EXPECT_EQ(w.type, "primitives");
  EXPECT_EQ(w.seed, 4u);
  EXPECT_DOUBLE_EQ(w.air_temperature_K, 294.15);
  EXPECT_DOUBLE_EQ(w.rock_temperature_K, 297.15);  // rock is a mine tunnel's; 24 C elsewhere
  ASSERT_EQ(w.statics.size(), 1u);
  ASSERT_EQ(w.actors.size(), 3u);
  EXPECT_EQ(w.actors[0].name, "walker");
  EXPECT_EQ(w.actors[1].name, "person1");
  EXPECT_EQ(w.actors[2].name, "vehicle");
  for (int i = 0; i < 3; ++i) EXPECT_EQ(w.actors[i].instance_id, kFirstActorInstance + i);
  EXPECT_EQ(w.actors[0].kind, ActorKind::kPerson);
  EXPECT_EQ(w.actors[1].person_index, 1);
  EXPECT_EQ(w.actors[2].kind, ActorKind::kVehicle);
  EXPECT_EQ(w.vehicle_actor, 2);
  EXPECT_EQ(w.FindActor(kFirstActorInstance + 2), &w.actors[2]);
  EXPECT_EQ(w.FindActor(7), nullptr);
  // The mount point: the front edge of the LHD's cab roof.
  EXPECT_NEAR(w.X_VMount.translation().z(), 2.12, 1e-12);
  EXPECT_GT(w.X_VMount.translation().x(), 0);
  std::size_t triangles = w.statics[0].mesh.TriangleCount();
  for (const Actor& a : w.actors) {
    for (const ActorPart& p : a.parts) triangles += p.mesh.TriangleCount();
  }
  EXPECT_EQ(w.TriangleCount(), triangles);
}

// A hard hat brings a cap lamp: a near-infrared source in front of the head that moves with it.
TEST(WorldBuilder, CapLampIsALampThatMovesWithTheHead) {
  core::Scenario s = PrimitivesScenario();
  s.people[0].hard_hat = true;
  const World w = BuildWorld(s, MaterialLibrary::Default());
  ASSERT_EQ(w.actors[0].lamps.size(), 1u);
  EXPECT_TRUE(w.actors[1].lamps.empty());
  const int part = w.actors[0].lamp_parts[0];
  EXPECT_EQ(w.actors[0].parts[part].name, "cap_lamp");
  const auto motion = MakeScriptedMotion(w, s);
  for (double t : {0.0, 1.0}) {
    const WorldPose pose = motion->PoseAt(t);
    const std::vector<NirLamp> lamps = LampsAt(w, pose);
    ASSERT_EQ(lamps.size(), 1u);
    // In front of the lamp's lens, pointing along the body's forward axis, at head height.
    const Bounds lens = w.actors[0].parts[part].mesh.ComputeBounds();
    const core::Transform& X_WP = pose.X_WP[0][part];
    EXPECT_NEAR((lamps[0].position_m - X_WP * (0.5 * (lens.lo + lens.hi))).norm(), 0.035, 0.01);
    const Vec3 forward = pose.X_WA[0].linear() * Vec3::UnitX();
    EXPECT_GT(lamps[0].axis.dot(forward), 0.98);
    EXPECT_GT(lamps[0].position_m.z(), 0.85 * s.people[0].height_m);
  }
}

// A generator without keys.
struct SingleBoxConfig {
  core::Location where;
  template <typename V>
  void Visit(V*) {}
  std::optional<ConfigProblem> CrossKeyProblem() const { return std::nullopt; }
};

TEST(WorldBuilder, RegistryBuiltinsCustomAndUnknownType) {
  const std::vector<std::string> names = WorldGeneratorNames();
  for (const char* n : {"mine_tunnel", "office", "primitives"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  }
  RegisterWorldGenerator("test_single_box", MakeWorldGenerator<SingleBoxConfig>(
                                                [](const SingleBoxConfig&, uint64_t, World* w) {
                                                  StaticObject s;
                                                  s.name = "box";
                                                  s.mesh = MakeBox(Vec3(1, 1, 1));
                                                  s.material = w->materials.Id("rock");
                                                  s.instance_id = 1;
                                                  w->statics.push_back(std::move(s));
                                                }));
  core::Scenario s;
  s.world.type = "test_single_box";
  const World w = BuildWorld(s, MaterialLibrary::Default());
  ASSERT_EQ(w.statics.size(), 1u);
  EXPECT_EQ(w.statics[0].name, "box");
  s.world.type = "mine_tunel";
  s.world.where = core::Location{"s.yaml", 6, 9};
  try {
    BuildWorld(s, MaterialLibrary::Default());
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_EQ(e.where().line, 6);
    EXPECT_NE(std::string(e.what()).find("(did you mean 'mine_tunnel'?)"), std::string::npos)
        << e.what();
  }
}

TEST(WorldBuilder, MineAndOfficeThroughTheRegistry) {
  core::Scenario s;
  s.world.type = "mine_tunnel";
  MineTunnelConfig tunnel;
  tunnel.length_m = 20;
  tunnel.mesh_resolution_m = 0.2;
  s.world.generator_config = tunnel;
  const World mine = BuildWorld(s, MaterialLibrary::Default());
  EXPECT_NE(testing::FindStatic(mine, "rock"), nullptr);
  s.world.type = "office";
  OfficeConfig office_config;
  office_config.desks = 2;
  s.world.generator_config = office_config;
  const World office = BuildWorld(s, MaterialLibrary::Default());
  EXPECT_EQ(testing::CountPrefix(office, "desk_"), 2);
}

// The walker: start (0, 0), then (3, 0) and (3, 4) at 1 m/s from t = 2 s; path length 7 m.
TEST(ScriptedMotion, PeopleFollowWaypointsAtTheirSpeed) {
  const core::Scenario s = PrimitivesScenario();
  const World w = BuildWorld(s, MaterialLibrary::Default());
  const ScriptedMotion motion(w, s);
  const double stride = 0.83 * 1.7;
  struct Expect {
    double t;
    Vec3 position;
    double heading_deg;
    bool moving;
  };
  for (const Expect& e :
       {Expect{0.0, Vec3(0, 0, 0), 45, false}, Expect{1.9, Vec3(0, 0, 0), 45, false},
        Expect{3.5, Vec3(1.5, 0, 0), 0, true}, Expect{4.9, Vec3(2.9, 0, 0), 0, true},
        Expect{6.0, Vec3(3, 1, 0), 90, true}, Expect{8.75, Vec3(3, 3.75, 0), 90, true},
        Expect{9.0, Vec3(3, 4, 0), 45, false}, Expect{100.0, Vec3(3, 4, 0), 45, false}}) {
    const ScriptedMotion::PersonState p = motion.PersonAt(0, e.t);
    EXPECT_LT((p.X_WB.translation() - e.position).norm(), 1e-12)
        << "t = " << e.t << ": " << p.X_WB.translation().transpose();
    EXPECT_NEAR(core::RpyDegFromRotation(p.X_WB.linear()).z(), e.heading_deg, 1e-9) << e.t;
    EXPECT_EQ(p.moving, e.moving) << e.t;
    EXPECT_EQ(p.pose, e.moving ? PersonPose::kWalking : PersonPose::kStanding) << e.t;
    const double walked = std::clamp(e.t - 2.0, 0.0, 7.0);
    EXPECT_NEAR(p.distance_m, walked, 1e-12) << e.t;
    const double cycles = walked / stride;
    EXPECT_NEAR(p.gait_phase, cycles - std::floor(cycles), 1e-12) << e.t;
  }
  // The sitter never moves and keeps its pose and heading.
  const ScriptedMotion::PersonState sitter = motion.PersonAt(1, 5.0);
  EXPECT_FALSE(sitter.moving);
  EXPECT_EQ(sitter.pose, PersonPose::kSitting);
  EXPECT_NEAR(core::RpyDegFromRotation(sitter.X_WB.linear()).z(), -90, 1e-9);
  EXPECT_TRUE(sitter.X_WB.translation().isApprox(Vec3(-2, 1, 0)));
}

// Gait phase advances with distance: one stride of walking is one full cycle.
TEST(ScriptedMotion, GaitPhaseAdvancesWithDistance) {
  const core::Scenario s = PrimitivesScenario();
  const World w = BuildWorld(s, MaterialLibrary::Default());
  const ScriptedMotion motion(w, s);
  const double stride = 0.83 * 1.7;
  const double t0 = 2.2;
  const ScriptedMotion::PersonState a = motion.PersonAt(0, t0);
  const ScriptedMotion::PersonState b = motion.PersonAt(0, t0 + 0.25 * stride);  // 1 m/s
  const ScriptedMotion::PersonState c = motion.PersonAt(0, t0 + stride);
  EXPECT_NEAR(b.gait_phase - a.gait_phase, 0.25, 1e-9);
  EXPECT_NEAR(c.gait_phase, a.gait_phase, 1e-9);
}

TEST(ScriptedMotion, WorldPoseComposesBodyAndPartTransforms) {
  const core::Scenario s = PrimitivesScenario();
  const World w = BuildWorld(s, MaterialLibrary::Default());
  const auto motion = MakeScriptedMotion(w, s);
  const double t = 3.1;
  const WorldPose pose = motion->PoseAt(t);
  EXPECT_DOUBLE_EQ(pose.time_s, t);
  ASSERT_EQ(pose.X_WP.size(), w.actors.size());
  ASSERT_EQ(pose.X_WA.size(), w.actors.size());
  for (std::size_t a = 0; a < w.actors.size(); ++a) {
    EXPECT_EQ(pose.X_WP[a].size(), w.actors[a].parts.size());
  }
  // Person 0: X_WP = X_WB * X_BP with the scripted state.
  const ScriptedMotion& sm = dynamic_cast<const ScriptedMotion&>(*motion);
  const ScriptedMotion::PersonState p = sm.PersonAt(0, t);
  PersonSpec spec;
  spec.height_m = 1.7;
  const std::vector<Transform> X_BP = PersonPartTransforms(spec, p.pose, p.gait_phase);
  for (std::size_t i = 0; i < X_BP.size(); ++i) {
    EXPECT_TRUE(pose.X_WP[0][i].isApprox(p.X_WB * X_BP[i], 1e-12)) << i;
  }
  EXPECT_TRUE(pose.X_WA[0].isApprox(p.X_WB, 1e-12));
  // The vehicle: start (5, 1) + 2 m/s x t along 30 degrees; wheels turn by distance / r.
  const double d = 2.0 * t, h = core::DegToRad(30);
  const Vec3 expected(5 + d * std::cos(h), 1 + d * std::sin(h), 0);
  EXPECT_TRUE(pose.X_WV.translation().isApprox(expected, 1e-12));
  EXPECT_NEAR(core::RpyDegFromRotation(pose.X_WV.linear()).z(), 30, 1e-9);
  EXPECT_TRUE(pose.X_WA[2].isApprox(pose.X_WV, 1e-12));
  const VehicleModel lhd = MakeVehicle(VehicleType::kLhd, w.materials);
  const int wheel = lhd.wheels[0];
  const Transform X_VW = pose.X_WV.inverse() * pose.X_WP[2][wheel];
  EXPECT_TRUE(X_VW.translation().isApprox(lhd.X_VP[wheel].translation(), 1e-9));
  const Eigen::AngleAxisd spin(X_VW.linear());
  const double expected_angle = std::remainder(d / lhd.wheel_radius_m, 2 * core::kPi);
  EXPECT_NEAR(std::remainder(spin.angle() * spin.axis().y(), 2 * core::kPi), expected_angle, 1e-9);
  // A non-wheel part stays at rest in the vehicle frame.
  EXPECT_TRUE(pose.X_WP[2][0].isApprox(pose.X_WV * lhd.X_VP[0], 1e-12));
}

// The motion keeps what it needs of the world: it may outlive the World it was made for.
TEST(ScriptedMotion, OutlivesItsWorld) {
  const core::Scenario s = PrimitivesScenario();
  std::unique_ptr<PoseSource> motion;
  std::size_t parts = 0;
  {
    const World w = BuildWorld(s, MaterialLibrary::Default());
    motion = MakeScriptedMotion(w, s);
    parts = w.actors[1].parts.size();
  }
  const WorldPose pose = motion->PoseAt(1.0);
  ASSERT_EQ(pose.X_WP.size(), 3u);
  EXPECT_EQ(pose.X_WP[1].size(), parts);
}

TEST(Vehicle, DimensionsHotPartsAndMount) {
  const MaterialLibrary& lib = MaterialLibrary::Default();
  for (VehicleType type : {VehicleType::kLhd, VehicleType::kUtility, VehicleType::kOfficeRobot}) {
    const VehicleModel m = MakeVehicle(type, lib);
    EXPECT_EQ(m.parts.size(), m.X_VP.size());
    EXPECT_NEAR(m.bounds.lo.z(), 0.0, 1e-6);  // wheels on the floor
    EXPECT_GE(m.wheels.size(), 2u);
    bool hot = false;
    for (const ActorPart& p : m.parts) {
      EXPECT_TRUE(testing::MeshValid(p.mesh)) << p.name;
      const Material& mat = lib[p.material];
      EXPECT_EQ(mat.semantic_class, SemanticClass::kVehicle) << p.name;
      hot = hot || mat.temperature_source == TemperatureSource::kFixed || mat.offset_K >= 10;
    }
    EXPECT_TRUE(hot) << static_cast<int>(type);
    // The mount point is on top of the vehicle.
    EXPECT_NEAR(m.X_VMount.translation().z(), m.bounds.hi.z(), 0.05);
  }
  const VehicleModel lhd = MakeVehicle(VehicleType::kLhd, lib);
  EXPECT_NEAR(lhd.bounds.hi.x(), 4.1, 1e-6);
  EXPECT_NEAR(lhd.bounds.lo.x(), -1.8, 1e-6);
  EXPECT_NEAR(lhd.bounds.hi.y() - lhd.bounds.lo.y(), 1.9, 1e-6);
  const VehicleModel parked = MakeVehicle(VehicleType::kUtility, lib, ParkedMachineMaterials());
  for (const ActorPart& p : parked.parts) {
    EXPECT_EQ(lib[p.material].semantic_class, SemanticClass::kMachine) << p.name;
  }
  EXPECT_THROW(ParseVehicleType("truck"), core::Error);
}

}  // namespace
}  // namespace tofir::scenes
