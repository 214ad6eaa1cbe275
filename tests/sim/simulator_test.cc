// Closed-form checks of the simulation: braking distance, speed and path following, gait, and
// the default scenario's crossing person hit without braking and spared by an early brake;
// reversing: the same speed and stopping distance backwards, and a person behind hit by the rear.
#include "sim/simulator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

#include "core/error.h"
#include "core/scenario.h"
#include "scenes/actors/person.h"
#include "scenes/world/world_builder.h"

namespace tofir::sim {
namespace {

// A flat primitives world (one far box) with a vehicle, and the rig fixed in the world.
std::string FlatScenario(const std::string& vehicle, const std::string& people = "") {
  return "name: flat\n"
         "world:\n"
         "  type: primitives\n"
         "  objects:\n"
         "    - {shape: box, size_m: [1, 1, 1], pose_m: [-40, 30, 0.5]}\n"
         "vehicle:\n" +
         vehicle + people +
         "rig:\n"
         "  mount: world\n"
         "  sensors:\n"
         "    - {name: tof, model: sr4000}\n";
}

struct SimRun {
  core::Scenario scenario;
  scenes::World world;
  std::unique_ptr<Simulator> sim;
  explicit SimRun(const std::string& text, const std::string& name = "t.yaml")
      : scenario(core::LoadScenarioString(text, name)),
        world(scenes::BuildWorld(scenario, scenes::MaterialLibrary::Default())),
        sim(std::make_unique<Simulator>(world, scenario)) {}
  double X(double t) const { return sim->track().PoseAt(t).X_WV.translation().x(); }
};

// Stopping distance after an alert: v t_r + v^2 / (2 a), a = min(brake limit, friction g).
void ExpectStoppingDistance(double friction, double brake_decel) {
  const double v = 3.0, reaction = 1.0, alert = 0.5;
  std::ostringstream vehicle;
  vehicle << "  type: lhd\n  speed_mps: " << v << "\n  reaction_s: " << reaction
          << "\n  friction: " << friction << "\n  brake_decel_mps2: " << brake_decel
          << "\n  brake_alert_s: " << alert << "\n";
  SimRun run(FlatScenario(vehicle.str()));
  run.sim->AdvanceTo(5.0);
  const double a = std::min(brake_decel, friction * 9.81);
  const double expected = v * reaction + v * v / (2 * a);
  const double travelled = run.X(5.0) - run.X(alert);
  // 5 %: the bound; the solver's soft contacts stay far below.
  EXPECT_NEAR(travelled, expected, 0.05 * expected) << "friction " << friction;
  EXPECT_NEAR(run.sim->vehicle_state().speed_mps, 0, 1e-3);
}

// The braking record of the same stop: brakes on at alert + reaction (the first step at or
// after it), the stop v / a later after v^2 / (2 a).
TEST(Simulator, BrakingRecordTimesAndStoppingDistance) {
  const double v = 3.0, reaction = 1.0, alert = 0.5, a = 2.0;
  SimRun run(
      FlatScenario("  type: lhd\n  speed_mps: 3\n  reaction_s: 1\n  friction: 0.8\n"
                   "  brake_decel_mps2: 2\n  brake_alert_s: 0.5\n"));
  run.sim->AdvanceTo(1.0);
  EXPECT_FALSE(run.sim->braking().braking());
  run.sim->AdvanceTo(5.0);
  const BrakingRecord& b = run.sim->braking();
  ASSERT_TRUE(b.braking());
  ASSERT_TRUE(b.stopped());
  EXPECT_NEAR(b.brake_start_s, alert + reaction, run.sim->timestep_s() + 1e-9);
  EXPECT_GE(b.brake_start_s, alert + reaction - 1e-9);
  EXPECT_NEAR(b.speed_at_brake_mps, v, 0.01 * v);
  EXPECT_NEAR(b.stop_s - b.brake_start_s, v / a, 0.05 * v / a);
  EXPECT_NEAR(b.stopping_distance_m, v * v / (2 * a), 0.05 * v * v / (2 * a));
  // The distance along the track agrees.
  EXPECT_NEAR(run.X(b.stop_s) - run.X(b.brake_start_s), b.stopping_distance_m, 0.01);
}

TEST(Simulator, StoppingDistanceFrictionLimited) { ExpectStoppingDistance(0.4, 8.0); }

TEST(Simulator, StoppingDistanceBrakeLimited) { ExpectStoppingDistance(0.8, 2.0); }

TEST(Simulator, VehicleFollowsSpeedAndPath) {
  SimRun run(FlatScenario("  type: utility\n  speed_mps: 2.5\n  heading_deg: 30\n"));
  run.sim->AdvanceTo(4.0);
  const core::Vec3 p0 = run.sim->track().PoseAt(0).X_WV.translation();
  const core::Vec3 p4 = run.sim->track().PoseAt(4).X_WV.translation();
  const core::Vec3 d = p4 - p0;
  EXPECT_NEAR(d.norm(), 10.0, 0.02 * 10.0);
  // Along the heading: the sideways offset is within 2 % of the distance.
  const core::Vec3 heading(std::cos(core::DegToRad(30)), std::sin(core::DegToRad(30)), 0);
  EXPECT_LT((d - d.dot(heading) * heading).norm(), 0.02 * 10.0);
  EXPECT_NEAR(run.sim->vehicle_state().speed_mps, 2.5, 0.02 * 2.5);
}

// The two-wheeled office robot on a flat floor: rests level on its wheels and caster (its centre
// of mass ahead of the axle), its base on the floor, and holds its speed.
TEST(Simulator, OfficeRobotStaysLevelOnFlatFloor) {
  SimRun run(FlatScenario("  type: office_robot\n  speed_mps: 0.8\n  heading_deg: 0\n"));
  run.sim->AdvanceTo(6.0);
  const double z0 = run.sim->track().PoseAt(0).X_WV.translation().z();
  EXPECT_NEAR(z0, 0.0, 0.005);
  for (double t = 0.0; t <= 6.0; t += 0.1) {
    const core::Transform X = run.sim->track().PoseAt(t).X_WV;
    const core::Vec3 x = X.linear().col(0), y = X.linear().col(1);
    const double pitch = std::asin(std::clamp(x.z(), -1.0, 1.0));
    const double roll = std::asin(std::clamp(y.z(), -1.0, 1.0));
    ASSERT_LT(std::abs(pitch), core::DegToRad(2)) << "t " << t;
    ASSERT_LT(std::abs(roll), core::DegToRad(2)) << "t " << t;
    ASSERT_NEAR(X.translation().z(), 0.0, 0.005) << "t " << t;
  }
  const core::Vec3 d =
      run.sim->track().PoseAt(6).X_WV.translation() - run.sim->track().PoseAt(1).X_WV.translation();
  EXPECT_NEAR(d.x(), 0.8 * 5, 0.02 * 0.8 * 5);
  EXPECT_LT(std::abs(d.y()), 0.02 * 0.8 * 5);
  EXPECT_NEAR(run.sim->vehicle_state().speed_mps, 0.8, 0.02 * 0.8);
}

// An advisory alert halves the target speed after the reaction time.
TEST(Simulator, AdvisoryAlertHalvesTheTargetSpeed) {
  SimRun run(FlatScenario("  type: utility\n  speed_mps: 2\n  reaction_s: 0.5\n"));
  run.sim->AdvanceTo(1.0);
  run.sim->RaiseAlert(AlertLevel::kAdvisory, 1.0);
  run.sim->AdvanceTo(1.4);
  EXPECT_NEAR(run.sim->vehicle_state().speed_mps, 2.0, 0.02 * 2.0);  // still reacting
  run.sim->AdvanceTo(6.0);
  EXPECT_NEAR(run.sim->vehicle_state().speed_mps, 1.0, 0.02 * 1.0);
  EXPECT_FALSE(run.sim->braking().braking());
}

// An intervention alert raised through the simulator brakes to a stop after the reaction time.
TEST(Simulator, InterventionAlertBrakesToAStop) {
  SimRun run(
      FlatScenario("  type: utility\n  speed_mps: 2\n  reaction_s: 0.5\n"
                   "  brake_decel_mps2: 2\n"));
  run.sim->AdvanceTo(1.0);
  run.sim->RaiseAlert(AlertLevel::kIntervention, 1.0);
  run.sim->AdvanceTo(4.0);
  const BrakingRecord& b = run.sim->braking();
  ASSERT_TRUE(b.stopped());
  EXPECT_NEAR(b.brake_start_s, 1.5, run.sim->timestep_s() + 1e-9);
  EXPECT_NEAR(b.stopping_distance_m, 1.0, 0.05);  // 2^2 / (2 x 2)
  EXPECT_NEAR(run.sim->vehicle_state().speed_mps, 0, 1e-3);
}

// Without a vehicle there is no controller: alerts are ignored, controller() says why.
TEST(Simulator, NoVehicleNoController) {
  const std::string text =
      "name: empty\n"
      "world:\n"
      "  type: primitives\n"
      "  objects:\n"
      "    - {shape: box, size_m: [1, 1, 1], pose_m: [5, 0, 0.5]}\n"
      "rig:\n"
      "  mount: world\n"
      "  sensors:\n"
      "    - {name: tof, model: sr4000}\n";
  SimRun run(text);
  EXPECT_FALSE(run.sim->has_controller());
  EXPECT_NO_THROW(run.sim->RaiseAlert(AlertLevel::kIntervention, 0.0));
  EXPECT_THROW(run.sim->controller(), core::Error);
  run.sim->AdvanceTo(0.1);
  EXPECT_FALSE(run.sim->braking().braking());
}

TEST(Simulator, SpeedProfileAndDriveLimit) {
  // From 1 m/s up to 3 m/s at t = 1 s: the drive's 1 m/s^2 limit makes that take about 2 s.
  SimRun run(
      FlatScenario("  speed_mps: 1\n  drive_accel_mps2: 1\n  speed_profile:\n"
                   "    - {time_s: 1, speed_mps: 3}\n"));
  run.sim->AdvanceTo(1.5);
  const double v15 = run.sim->vehicle_state().speed_mps;
  EXPECT_LT(v15, 1.6);  // at most 1 + 0.5 s x 1 m/s^2
  EXPECT_GT(v15, 1.3);
  run.sim->AdvanceTo(6.0);
  EXPECT_NEAR(run.sim->vehicle_state().speed_mps, 3.0, 0.02 * 3.0);
}

TEST(Simulator, PersonFollowsPathWithGaitFromDistance) {
  SimRun run(
      FlatScenario("  speed_mps: 0\n  start_m: [-20, -10, 0]\n",
                   "people:\n"
                   "  - name: walker\n"
                   "    start_m: [0, 5, 0]\n"
                   "    waypoints_m: [[10, 5, 0]]\n"
                   "    speed_mps: 1.4\n"
                   "    height_m: 1.8\n"
                   "    events: [{time_s: 2, pose: crouching}, {time_s: 2.5, pose: walking}]\n"));
  run.sim->AdvanceTo(4.0);
  const scenes::PersonSpec spec = scenes::PersonSpecFromConfig(run.scenario.people[0]);
  // Walking time at t = 4: 2 s, a 0.5 s crouch, then 1.5 s.
  const double s = 1.4 * 3.5;
  const scenes::WorldPose pose = run.sim->track().PoseAt(4.0);
  EXPECT_NEAR(pose.X_WA[0].translation().x(), s, 0.02 * s);
  EXPECT_NEAR(pose.X_WA[0].translation().y(), 5.0, 1e-9);
  // Every part where the gait at phase s / stride puts it.
  const std::vector<core::Transform> X_BP = scenes::PersonPartTransforms(
      spec, scenes::PersonPose::kWalking, s / scenes::StrideLength(spec));
  for (std::size_t p = 0; p < X_BP.size(); ++p) {
    EXPECT_LT(((pose.X_WA[0] * X_BP[p]).translation() - pose.X_WP[0][p].translation()).norm(), 1e-6)
        << scenes::PersonSegmentName(static_cast<int>(p));
  }
  // During the crouch the person stands still.
  EXPECT_NEAR(run.sim->track().PoseAt(2.1).X_WA[0].translation().x(),
              run.sim->track().PoseAt(2.4).X_WA[0].translation().x(), 1e-9);
}

// The default scenario with a coarse tunnel mesh (same people, vehicle and geometry layout).
std::string DefaultScenario(const std::string& vehicle_extra) {
  std::ifstream in(std::string(TOFIR_SOURCE_DIR) + "/assets/scenarios/mine_default.yaml");
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  auto replace = [&](const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  replace("mesh_resolution_m: 0.05", "mesh_resolution_m: 0.5");
  replace("  reaction_s: 1.0\n", "  reaction_s: 1.0\n" + vehicle_extra);
  return text;
}

// Four people in the path are all hit at once without overflowing MuJoCo's contact buffer
// (sized from the moving geoms), each once, the nearer three when the front reaches x = 12.
TEST(Simulator, SeveralPeopleHitAtOnce) {
  SimRun run(FlatScenario("  {type: lhd, start_m: [0, 0, 0], speed_mps: 3.0}\n",
                          "people:\n"
                          "  - {name: a, start_m: [12, 0, 0]}\n"
                          "  - {name: b, start_m: [12, 0.6, 0], pose: sitting}\n"
                          "  - {name: c, start_m: [12, -0.6, 0], pose: crouching}\n"
                          "  - {name: d, start_m: [13, 0.3, 0]}\n"));
  run.sim->AdvanceTo(5.0);
  ASSERT_EQ(run.sim->collisions().size(), 4u);
  for (int i = 0; i < 3; ++i) EXPECT_LT(run.sim->collisions()[i].time_s, 2.8);
}

TEST(Simulator, DefaultScenarioCrossingPersonIsHitWithoutBraking) {
  SimRun run(DefaultScenario(""), "mine_default.yaml");
  run.sim->AdvanceTo(6.0);
  ASSERT_EQ(run.sim->collisions().size(), 1u);
  const CollisionEvent& hit = run.sim->collisions()[0];
  EXPECT_EQ(hit.person, "crossing");
  // The lhd's front (4.1 m ahead of its origin at x = 5) reaches the person's body at about
  // x = 22 - 0.2 m at (22 - 0.2 - 9.1) / 3 = 4.23 s; a swinging arm or leg reaches 0.3 m
  // further (0.1 s).
  EXPECT_NEAR(hit.time_s, 4.23, 0.15);
  EXPECT_NEAR(hit.vehicle_speed_mps, 3.0, 0.01);
  EXPECT_EQ(run.sim->proximity()[0].min_distance_m, 0.0);
}

TEST(Simulator, DefaultScenarioEarlyBrakeAvoidsTheCrossingPerson) {
  // Alert at 2 s: braking from 3 s on stops the front at 9.1 + 3 x 3 + 9 / 6 = 19.6 m, 2 m short.
  SimRun run(DefaultScenario("  brake_alert_s: 2.0\n"), "mine_default.yaml");
  run.sim->AdvanceTo(8.0);
  EXPECT_TRUE(run.sim->collisions().empty());
  EXPECT_NEAR(run.sim->vehicle_state().speed_mps, 0, 1e-3);
  EXPECT_GT(run.sim->proximity()[0].min_distance_m, 1.0);
  EXPECT_LT(run.sim->proximity()[0].min_distance_m, 3.0);
}

// vehicle.direction: reverse drives along -heading at speed_mps, reported as a positive speed
// along the travel; braking stops it within the same v t_r + v^2 / (2 a) (5 %).
TEST(Simulator, ReversingDrivesBackwardsAndBrakesLikeForward) {
  const double v = 3.0, reaction = 1.0, alert = 0.5, a = 2.0;
  SimRun run(FlatScenario(
      "  {type: lhd, start_m: [20, 0, 0], direction: reverse, speed_mps: 3, reaction_s: 1,\n"
      "   friction: 0.8, brake_decel_mps2: 2, brake_alert_s: 0.5}\n"));
  run.sim->AdvanceTo(alert);
  EXPECT_NEAR(run.X(alert) - run.X(0), -v * alert, 0.02 * v * alert);
  EXPECT_NEAR(run.sim->vehicle_state().speed_mps, v, 0.02 * v);
  run.sim->AdvanceTo(6.0);
  const double expected = v * reaction + v * v / (2 * a);
  EXPECT_NEAR(run.X(alert) - run.X(6.0), expected, 0.05 * expected);
  ASSERT_TRUE(run.sim->braking().stopped());
  EXPECT_NEAR(run.sim->braking().stopping_distance_m, v * v / (2 * a), 0.05 * v * v / (2 * a));
  // Still facing +x: the heading is where the front points.
  EXPECT_GT(run.sim->track().PoseAt(6.0).X_WV.linear()(0, 0), 0.999);
}

// A person 6 m behind the lhd's rear (1.8 m behind its origin) is hit by the rear after about
// (6 - 0.2) / 2 = 2.9 s at 2 m/s, at that speed.
TEST(Simulator, ReversingHitsAPersonBehind) {
  SimRun run(FlatScenario("  {type: lhd, start_m: [20, 0, 0], direction: reverse, speed_mps: 2}\n",
                          "people:\n  - {name: behind, start_m: [12.2, 0, 0]}\n"));
  run.sim->AdvanceTo(5.0);
  ASSERT_EQ(run.sim->collisions().size(), 1u);
  EXPECT_NEAR(run.sim->collisions()[0].time_s, 2.9, 0.15);
  EXPECT_NEAR(run.sim->collisions()[0].vehicle_speed_mps, 2.0, 0.02);
  EXPECT_LT(run.sim->collisions()[0].position_m.x(), 20.0 - 1.7);
}

}  // namespace
}  // namespace tofir::sim
