// Tests of the rig: sensor poses on the rig, the rig in the world, and the calibration.
#include "sensor_models/rig/rig.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/math.h"

namespace tofir::sensors {
namespace {

using core::MakeTransform;
using core::Transform;
using core::Vec2;
using core::Vec3;

core::Scenario TwoSensorScenario(const std::string& mount) {
  core::Scenario s;
  s.rig.mount = mount;
  s.rig.pose_m = Vec3(1.5, 0, 1.8);
  s.rig.rpy_deg = Vec3(0, 10, 0);  // pitched 10 deg down
  core::SensorConfig tof;
  tof.name = "tof";
  tof.model = "sr4000";
  tof.pose_m = Vec3(0, 0.07, 0);
  core::SensorConfig ir;
  ir.name = "thermal";
  ir.model = "flir_a300";
  ir.rate_hz = 9;
  ir.rpy_deg = Vec3(0, 0, 90);  // looking to the left of the rig
  s.rig.sensors = {tof, ir};
  if (mount == "vehicle") s.vehicle = core::VehicleConfig();
  return s;
}

TEST(RigTest, SensorPoseOnRigLooksAlongTheBodyX) {
  core::SensorConfig s;
  s.pose_m = Vec3(0.1, 0.2, 0.3);
  const Transform X_RS = SensorPoseOnRig(s);
  // Camera z (forward) = rig x, camera x (right) = rig -y, camera y (down) = rig -z.
  EXPECT_TRUE(X_RS.linear().col(2).isApprox(Vec3::UnitX()));
  EXPECT_TRUE(X_RS.linear().col(0).isApprox(-Vec3::UnitY()));
  EXPECT_TRUE(X_RS.linear().col(1).isApprox(-Vec3::UnitZ()));
  EXPECT_TRUE(X_RS.translation().isApprox(s.pose_m));
  s.rpy_deg = Vec3(0, 0, 90);
  EXPECT_TRUE(SensorPoseOnRig(s).linear().col(2).isApprox(Vec3::UnitY(), 1e-12));
}

TEST(RigTest, CalibrationFromScenario) {
  const Rig rig(TwoSensorScenario("world"));
  ASSERT_EQ(rig.size(), 2);
  const core::SensorCalibration* tof = rig.calibration().Find("tof");
  ASSERT_NE(tof, nullptr);
  EXPECT_EQ(tof->model, "sr4000");
  EXPECT_EQ(tof->intrinsics.width, 176);
  EXPECT_DOUBLE_EQ(tof->rate_hz, 30);                         // from the preset
  EXPECT_DOUBLE_EQ(rig.calibration().sensors[1].rate_hz, 9);  // the scenario's rate_hz
  EXPECT_EQ(rig.Find("thermal"), 1);
  EXPECT_EQ(rig.Find("kinect"), -1);
}

TEST(RigTest, WorldPosesOfSensors) {
  scenes::World world;
  // The vehicle model's mount point does not move the rig: rig.pose_m is in the vehicle frame.
  world.X_VMount = MakeTransform(Vec3(2.0, 0, 0.5), Vec3::Zero());
  scenes::WorldPose pose;
  pose.X_WV = MakeTransform(Vec3(10, 3, 0), Vec3(0, 0, 30));

  // World mount: the rig pose alone.
  const Rig fixed(TwoSensorScenario("world"));
  EXPECT_TRUE(fixed.X_WR(world, pose).isApprox(MakeTransform(Vec3(1.5, 0, 1.8), Vec3(0, 10, 0))));

  // Vehicle mount: X_WV * X_VR, then X_RS.
  const Rig rig(TwoSensorScenario("vehicle"));
  const Transform X_WR = pose.X_WV * MakeTransform(Vec3(1.5, 0, 1.8), Vec3(0, 10, 0));
  EXPECT_TRUE(rig.X_WR(world, pose).isApprox(X_WR, 1e-12));
  const Transform X_WS = rig.X_WS(world, pose, 0);
  EXPECT_TRUE(X_WS.isApprox(X_WR * rig.calibration().sensors[0].X_RS, 1e-12));

  // A point 5 m straight ahead of the ToF camera's body frame projects to the image centre.
  const Vec3 ahead_W = X_WR * (Vec3(0, 0.07, 0) + 5.0 * Vec3::UnitX());
  Vec2 pixel;
  ASSERT_TRUE(rig.calibration().sensors[0].intrinsics.Project(X_WS.inverse() * ahead_W, &pixel));
  EXPECT_NEAR(pixel.x(), 87.5, 1e-9);
  EXPECT_NEAR(pixel.y(), 71.5, 1e-9);
  // The vehicle is 30 deg yawed and the rig pitched down 10 deg: the camera looks that way.
  const Vec3 forward_W = X_WS.linear().col(2);
  EXPECT_NEAR(core::RadToDeg(std::atan2(forward_W.y(), forward_W.x())), 30, 1e-9);
  EXPECT_NEAR(core::RadToDeg(std::asin(-forward_W.z())), 10, 1e-9);
}

TEST(RigTest, VehicleMountNeedsAVehicle) {
  core::Scenario s = TwoSensorScenario("vehicle");
  s.vehicle.reset();
  s.rig.where = core::Location{"scenario.yaml", 30, 3};
  try {
    Rig rig(s);
    FAIL() << "expected core::Error";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.where().line, 30);
    EXPECT_NE(std::string(e.what()).find("no vehicle"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace tofir::sensors
