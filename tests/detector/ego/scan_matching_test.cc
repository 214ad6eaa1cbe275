// Scan matching on synthetic depth clouds: a pinhole range sensor ray-cast into a drift-like
// box scene (floor, walls, roof, pillars, a crate) from two vehicle poses a known rigid planar
// motion apart. Closed form: ICP must return that motion. Also: a walking person in the scene,
// a featureless corridor (x unobservable: the odometry's x is kept), the wrap rule, and the
// pose chain with its fall-back to the odometry.
#include "detector/ego/scan_matching.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "core/error.h"
#include "detector/ego/icp_odometry.h"

namespace tofir::detector {
namespace {

struct Box {
  core::Vec3 lo, hi;
};

// The scene in the world frame: the drift's inside (the ray leaves it) and solid boxes in it.
struct Scene {
  Box drift;
  std::vector<Box> solids;
};

// Ray–box slab test: the entry and exit distances (entry > exit: a miss).
std::pair<double, double> Slabs(const Box& b, const core::Vec3& o, const core::Vec3& d) {
  double t0 = -std::numeric_limits<double>::infinity();
  double t1 = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    const double ta = (b.lo[a] - o[a]) / d[a], tb = (b.hi[a] - o[a]) / d[a];
    t0 = std::max(t0, std::min(ta, tb));
    t1 = std::min(t1, std::max(ta, tb));
  }
  return {t0, t1};
}

double Cast(const Scene& scene, const core::Vec3& o, const core::Vec3& d) {
  double t = Slabs(scene.drift, o, d).second;  // the drift's walls from inside
  for (const Box& b : scene.solids) {
    const auto [t0, t1] = Slabs(b, o, d);
    if (t0 <= t1 && t0 > 0) t = std::min(t, t0);
  }
  return t;
}

// A 120 x 90 pixel, 70° x 55° pinhole at the rig origin looking along the rig's x, range noise
// N(0, 5 mm²), readings up to 10 m; the vehicle at planar pose `vehicle` in the world.
DepthCloud RenderCloud(const Scene& scene, const Pose2& vehicle, const core::Transform& X_VR,
                       uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.005);
  const core::Transform X_WR = vehicle.X_OV() * X_VR;
  DepthCloud cloud;
  cloud.sensor = "depth";
  cloud.time_s = vehicle.time_s;
  const int width = 120, height = 90;
  const double fx = 0.5 * width / std::tan(core::DegToRad(35));
  const double fy = 0.5 * height / std::tan(core::DegToRad(27.5));
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      const core::Vec3 ray_R =
          core::Vec3(1, -(u + 0.5 - 0.5 * width) / fx, -(v + 0.5 - 0.5 * height) / fy).normalized();
      const double r = Cast(scene, X_WR.translation(), X_WR.linear() * ray_R) + noise(rng);
      if (r < 10) cloud.points_R.push_back(r * ray_R);
    }
  }
  return cloud;
}

// A drift 5 m wide and 4 m high; pillars every 3.5 m alternating sides; a crate on the floor.
Scene DriftScene() {
  Scene s;
  s.drift = {{-5, -2.5, 0}, {40, 2.5, 4}};
  for (int i = 0; i < 8; ++i) {
    const double x = 2.0 + 3.5 * i, side = i % 2 ? 1.0 : -1.0;
    s.solids.push_back({{x, side * 2.5 - 0.2, 0}, {x + 0.4, side * 2.5 + 0.2, 4}});
  }
  s.solids.push_back({{7.5, 0.3, 0}, {8.5, 1.3, 1.0}});
  return s;
}

core::Transform RigOnVehicle() {
  core::Transform X_VR = core::Transform::Identity();
  X_VR.translation() = core::Vec3(1.0, 0, 1.5);
  return X_VR;
}

// The truth a → b and an odometry increment off by 6 cm along, 3 cm across and 0.5°.
struct Motion {
  Pose2 a, b, truth, initial;
};
Motion TestMotion() {
  Motion m;
  m.a = {0.0, 0.0, 0.0, 0.0};
  m.b = {0.2, 0.5, 0.08, core::DegToRad(3)};
  m.truth = Between(m.a, m.b);
  m.initial = m.truth;
  m.initial.x_m += 0.06;
  m.initial.y_m -= 0.03;
  m.initial.yaw_rad += core::DegToRad(0.5);
  return m;
}

ScanMatch Match(const Scene& at_a, const Scene& at_b, const Motion& m,
                const IcpConfig& config = IcpConfig{}) {
  const core::Transform X_VR = RigOnVehicle();
  const BackgroundScan a = PrepareScan(RenderCloud(at_a, m.a, X_VR, 1), {}, X_VR, config);
  const BackgroundScan b = PrepareScan(RenderCloud(at_b, m.b, X_VR, 2), {}, X_VR, config);
  return MatchScans(a, b, m.initial, config);
}

// 5 mm noise over ~2000 voxels pins the walls to well under a millimetre; what is left is the
// voxel means of two different samplings of the same surfaces (up to voxel_m / 2 along a
// surface, which point-to-plane does not see, but at the pillars' edges it does): 1 cm and
// 0.1° hold with room over the measured 1–3 mm and 0.01–0.03°.
constexpr double kTolerance_m = 0.01;
const double kTolerance_rad = core::DegToRad(0.1);

TEST(ScanMatching, RecoversARigidPlanarMotion) {
  const Motion m = TestMotion();
  const ScanMatch match = Match(DriftScene(), DriftScene(), m);
  ASSERT_TRUE(match.accepted) << match.refusal;
  EXPECT_EQ(match.constrained, 3);
  EXPECT_NEAR(match.motion.x_m, m.truth.x_m, kTolerance_m);
  EXPECT_NEAR(match.motion.y_m, m.truth.y_m, kTolerance_m);
  EXPECT_NEAR(match.motion.yaw_rad, m.truth.yaw_rad, kTolerance_rad);
  EXPECT_GT(match.inlier_fraction, 0.9);
  EXPECT_LT(match.residual_m, 0.02);
}

TEST(ScanMatching, AWalkingPersonDoesNotMoveTheEstimate) {
  // A person 3 m ahead of the sensor walks 0.3 m across between the frames (1.5 m/s at 5 Hz);
  // nobody tells ICP about them: its rejection must drop their points.
  const Motion m = TestMotion();
  Scene at_a = DriftScene(), at_b = DriftScene();
  at_a.solids.push_back({{4.0, -0.6, 0}, {4.3, -0.1, 1.8}});
  at_b.solids.push_back({{4.0, -0.3, 0}, {4.3, 0.2, 1.8}});
  const ScanMatch match = Match(at_a, at_b, m);
  ASSERT_TRUE(match.accepted) << match.refusal;
  EXPECT_NEAR(match.motion.x_m, m.truth.x_m, kTolerance_m);
  EXPECT_NEAR(match.motion.y_m, m.truth.y_m, kTolerance_m);
  EXPECT_NEAR(match.motion.yaw_rad, m.truth.yaw_rad, kTolerance_rad);
}

TEST(ScanMatching, AFeaturelessCorridorKeepsTheOdometryAlongIt) {
  // Walls, floor and roof only: nothing fixes x. The odometry's x stays (to the rounding of the
  // remapping, 1 mm); y and the yaw come from the walls.
  Scene corridor = DriftScene();
  corridor.solids.clear();
  const Motion m = TestMotion();
  const ScanMatch match = Match(corridor, corridor, m);
  ASSERT_TRUE(match.accepted) << match.refusal;
  EXPECT_EQ(match.constrained, 2);
  EXPECT_NEAR(match.motion.x_m, m.initial.x_m, 0.001);
  EXPECT_NEAR(match.motion.y_m, m.truth.y_m, kTolerance_m);
  EXPECT_NEAR(match.motion.yaw_rad, m.truth.yaw_rad, kTolerance_rad);
}

TEST(ScanMatching, KeepsOnlyPointsThatCannotHaveWrapped) {
  // A ToF camera wrapping at 5 m, 1.5 m above the floor: a kept point's ray meets the floor
  // within 5 m, so it lies within 5 m of the sensor and below the horizon.
  const core::Transform X_VR = RigOnVehicle();
  DepthCloud cloud = RenderCloud(DriftScene(), {0, 0, 0, 0}, X_VR, 3);
  cloud.unambiguous_range_m = 5.0;
  const BackgroundScan scan = PrepareScan(cloud, {}, X_VR, IcpConfig{});
  ASSERT_GT(scan.points_normals_V.rows, kMinScanPoints);
  const core::Vec3 sensor_V = X_VR.translation();
  for (int i = 0; i < scan.points_normals_V.rows; ++i) {
    const float* p = scan.points_normals_V.ptr<float>(i);
    const core::Vec3 p_V(p[0], p[1], p[2]);
    EXPECT_LT((p_V - sensor_V).norm(), 5.0 + 0.1);  // a voxel mean may sit half a voxel out
    EXPECT_LT(p_V.z(), sensor_V.z());
  }
}

TEST(ScanMatching, DropsPointsNearPersonDetections) {
  const core::Transform X_VR = RigOnVehicle();
  const DepthCloud cloud = RenderCloud(DriftScene(), {0, 0, 0, 0}, X_VR, 4);
  Detection person;
  person.position_R = core::Vec3(3.0, 0.0, 0.0);  // vehicle frame (4, 0, 1.5)
  const IcpConfig config;
  const BackgroundScan scan = PrepareScan(cloud, {person}, X_VR, config);
  for (int i = 0; i < scan.points_normals_V.rows; ++i) {
    const float* p = scan.points_normals_V.ptr<float>(i);
    // A voxel mean may sit half a voxel diagonal (0.07 m) inside the clearance.
    EXPECT_GT(std::hypot(p[0] - 4.0, p[1] - 0.0), config.person_clearance_m - 0.08);
  }
}

TEST(IcpOdometry, ChainsMatchesAndFallsBackToTheOdometry) {
  // The vehicle drives a straight line at 2.5 m/s past the pillars; its odometry reads 4 %
  // fast. Clouds at 5 Hz: the chain follows the truth, the odometry runs 4 % ahead.
  const core::Transform X_VR = RigOnVehicle();
  DeadReckoning odometry;
  for (int k = 0; k <= 120; ++k) odometry.Add({0.01 * k, 2.5 * 1.04, 0.0});
  IcpOdometry icp(IcpConfig{}, X_VR);
  for (int k = 0; k <= 5; ++k) {
    const double t = 0.2 * k;
    icp.Add(RenderCloud(DriftScene(), {t, 2.5 * t, 0, 0}, X_VR, 10 + k), {}, odometry);
  }
  EXPECT_EQ(icp.matched_frames(), 5);
  EXPECT_EQ(icp.failed_frames(), 0);
  const Pose2 end = icp.PoseAt(1.0, odometry);
  EXPECT_NEAR(end.x_m, 2.5, 5 * kTolerance_m);  // five matches' errors add up at worst
  EXPECT_NEAR(end.y_m, 0.0, 5 * kTolerance_m);
  // Between clouds: linear; after the last: the odometry's motion since then (4 % fast).
  EXPECT_NEAR(icp.PoseAt(0.9, odometry).x_m, 0.5 * (icp.PoseAt(0.8, odometry).x_m + end.x_m),
              1e-12);
  EXPECT_NEAR(icp.PoseAt(1.1, odometry).x_m, end.x_m + 0.1 * 2.5 * 1.04 * std::cos(end.yaw_rad),
              1e-12);
  // An empty cloud cannot be matched: the odometry's increment is used and counted.
  DepthCloud empty;
  empty.time_s = 1.2;
  icp.Add(empty, {}, odometry);
  EXPECT_EQ(icp.matched_frames(), 6);
  EXPECT_EQ(icp.failed_frames(), 1);
  EXPECT_EQ(icp.last_match().refusal, "too few points");
  EXPECT_NEAR(icp.PoseAt(1.2, odometry).x_m, end.x_m + 0.2 * 2.5 * 1.04 * std::cos(end.yaw_rad),
              1e-12);
  EXPECT_THROW(icp.Add(empty, {}, odometry), core::Error);
}

}  // namespace
}  // namespace tofir::detector
