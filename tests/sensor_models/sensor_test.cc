// Tests of the sensor interface (sensor_models/sensor.h): the registry makes every shipped
// preset's sensor, the exposure windows, and for every sensor type the shared properties: the
// interface renders what the camera class renders, a reused workspace gives the bytes of a fresh
// one, 1 and N threads give the same bytes. The thermal state carries the bolometer lag.
#include "sensor_models/sensor.h"
#include "tests/sensor_models/sensor_test_scene.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "scenes/world/material.h"
#include "scenes/world/ray_scene.h"
#include "scenes/world/shapes.h"
#include "scenes/world/world.h"
#include "sensor_models/rig/sensor_preset.h"
#include "sensor_models/thermal/thermal_camera.h"
#include "sensor_models/tof/tof_camera.h"

namespace tofir::sensors {
namespace {

using core::Vec3;
using testing::CameraAtOrigin;
using testing::NoMotion;

// A world of two boxes at different depths and temperatures in front of a wall: depth edges
// and temperature edges for every sensor's adaptive paths.
scenes::World MakeWorld(double box_K = 305.0) {
  scenes::World w;
  w.type = "primitives";
  w.seed = 3;
  w.air_temperature_K = 293.15;
  w.rock_temperature_K = 293.15;
  auto material = [&](const std::string& name, double temperature_K) {
    scenes::Material m;
    m.name = name;
    m.reflectance_nir = 0.5;
    m.emissivity = 0.95;
    m.temperature_source = scenes::TemperatureSource::kFixed;
    m.temperature_K = temperature_K;
    m.semantic_class = scenes::SemanticClass::kWall;
    return w.materials.Add(m);
  };
  const int wall = material("wall", 293.15);
  const int box = material("box", box_K);
  auto add_box = [&](const Vec3& size, const Vec3& centre, int m, uint16_t id) {
    scenes::StaticObject s;
    s.name = "box" + std::to_string(id);
    s.mesh = scenes::MakeBox(size);
    s.mesh.Transform(core::MakeTransform(centre, Vec3::Zero()));
    s.material = m;
    s.instance_id = id;
    w.statics.push_back(std::move(s));
  };
  add_box(Vec3(0.1, 60, 60), Vec3(3.05, 0, 0), wall, 1);
  add_box(Vec3(0.4, 0.5, 0.6), Vec3(1.8, 0.2, 0.1), box, 2);
  add_box(Vec3(0.3, 0.3, 0.3), Vec3(2.4, -0.4, -0.2), box, 3);
  return w;
}

Exposure MakeExposure(int64_t frame_index, double time_s = 0) {
  Exposure e;
  e.time_s = time_s;
  e.frame_index = frame_index;
  e.seed = 17;
  e.sensor_id = 1;
  return e;
}

// The bytes of every image of a sensor frame, in a fixed order.
std::vector<uint8_t> FrameBytes(const SensorFrame& frame) {
  std::vector<uint8_t> bytes;
  auto add = [&](const auto& image) {
    const uint8_t* p = reinterpret_cast<const uint8_t*>(image.data());
    bytes.insert(bytes.end(), p, p + image.values().size() * sizeof(*image.data()));
  };
  if (const auto* tof = std::get_if<core::ToFFrame>(&frame)) {
    add(tof->distance_m);
    add(tof->amplitude_e);
    add(tof->confidence);
    for (const core::ImageF& b : tof->bucket_e) add(b);
  } else if (const auto* thermal = std::get_if<core::ThermalFrame>(&frame)) {
    add(thermal->counts);
    add(thermal->temperature_K);
  } else {
    const auto& sl = std::get<core::StructuredLightFrame>(frame);
    add(sl.depth_m);
    add(sl.disparity_px);
  }
  return bytes;
}

TEST(SensorRegistryTest, MakesEveryTypeAndNothingElse) {
  for (const char* type : {"tof", "thermal", "structured_light"}) {
    EXPECT_EQ(SensorRegistry().count(type), 1u) << type;
  }
  SensorPreset other = LoadSensorPreset("sr4000");
  other.type = "lidar";
  EXPECT_EQ(MakeSensor(other, {}), nullptr);
  const std::unique_ptr<Sensor> tof = MakeSensor(LoadSensorPreset("sr4000"), {});
  ASSERT_NE(tof, nullptr);
  EXPECT_NE(dynamic_cast<const ToFCamera*>(tof.get()), nullptr);
  const std::unique_ptr<Sensor> thermal = MakeSensor(LoadSensorPreset("flir_a300"), {});
  ASSERT_NE(thermal, nullptr);
  EXPECT_NE(dynamic_cast<const ThermalCamera*>(thermal.get()), nullptr);
  EXPECT_NE(dynamic_cast<ThermalState*>(thermal->MakeState().get()), nullptr);
  EXPECT_EQ(tof->MakeState(), nullptr);
}

TEST(SensorTest, ToFWindowsAreItsFourBuckets) {
  const ToFParameters p = ToFParameters::FromPreset(LoadSensorPreset("sr4000"));
  const ToFCamera tof(p);
  const std::vector<ExposureWindow> windows = tof.ExposureWindows();
  ASSERT_EQ(windows.size(), 4u);
  for (int k = 0; k < 4; ++k) {
    // Bucket k starts after k integrations and readouts and integrates for t_int.
    EXPECT_DOUBLE_EQ(windows[k].begin_s, k * (p.integration_time_s + p.readout_time_s));
    EXPECT_DOUBLE_EQ(windows[k].end_s, windows[k].begin_s + p.integration_time_s);
  }
  const std::unique_ptr<Sensor> kinect = MakeSensor(LoadSensorPreset("kinect_v1"), {});
  ASSERT_EQ(kinect->ExposureWindows().size(), 1u);
  EXPECT_EQ(kinect->ExposureWindows()[0].end_s, 0.0);
}

class EverySensorTest : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    sensor_ = MakeSensor(LoadSensorPreset(GetParam()), {});
    ASSERT_NE(sensor_, nullptr);
  }
  SensorFrame Render(const scenes::World& world, int threads, int64_t frame_index,
                     SensorWorkspace* workspace) const {
    scenes::RayScene scene(world);
    const NoMotion poses;
    const RenderContext context{&world, &scene, &poses,
                                [](const scenes::WorldPose&) { return CameraAtOrigin(); }, threads};
    SensorFrame frame;
    sensor_->Render(context, MakeExposure(frame_index), nullptr, workspace, &frame);
    return frame;
  }
  std::unique_ptr<Sensor> sensor_;
};

TEST_P(EverySensorTest, SameBytesForAnyThreadCountAndWorkspace) {
  const scenes::World world = MakeWorld();
  const std::vector<uint8_t> reference = FrameBytes(Render(world, 1, 2, nullptr));
  ASSERT_FALSE(reference.empty());
  // A workspace that rendered another frame (another noise key) before, on 4 threads.
  const std::unique_ptr<SensorWorkspace> workspace = sensor_->MakeWorkspace();
  const std::vector<uint8_t> other = FrameBytes(Render(world, 4, 1, workspace.get()));
  EXPECT_NE(other, reference);  // the frame index keys the noise
  EXPECT_EQ(FrameBytes(Render(world, 4, 2, workspace.get())), reference);
  EXPECT_EQ(FrameBytes(Render(world, 3, 2, nullptr)), reference);
}

INSTANTIATE_TEST_SUITE_P(Presets, EverySensorTest,
                         ::testing::Values("sr4000", "flir_a300", "kinect_v1"));

// The state carries the bolometer lag: after a frame of a 305 K box, a frame of a 325 K box one
// time constant later reads the box's radiance 1/e of the way back to the 305 K frame's
// (zero-order hold, docs/thermal.md), where a fresh state reads the 325 K box.
TEST(SensorTest, ThermalStateCarriesTheBolometerLag) {
  ThermalParameters p = ThermalParameters::FromPreset(LoadSensorPreset("flir_a300"));
  p.noise = false;
  const ThermalCamera camera(p);
  const NoMotion poses;
  auto render = [&](const scenes::World& world, double time_s, SensorState* state) {
    scenes::RayScene scene(world);
    SensorFrame frame;
    camera.Render(
        {&world, &scene, &poses, [](const scenes::WorldPose&) { return CameraAtOrigin(); }, 2},
        MakeExposure(0, time_s), state, nullptr, &frame);
    return std::get<core::ThermalFrame>(frame);
  };
  const scenes::World cool = MakeWorld(305.0), warm = MakeWorld(325.0);
  const core::ThermalFrame fresh_cool = render(cool, 0.0, nullptr);
  const core::ThermalFrame fresh_warm = render(warm, p.time_constant_s, nullptr);
  const std::unique_ptr<SensorState> state = camera.MakeState();
  render(cool, 0.0, state.get());
  const core::ThermalFrame lagged = render(warm, p.time_constant_s, state.get());
  // The image centre sees the near box. Radiance, not temperature, lags: compare radiances.
  const int u = p.intrinsics.width / 2, v = p.intrinsics.height / 2;
  auto radiance = [&](const core::ThermalFrame& f, int x, int y) {
    return camera.planck().Radiance(f.temperature_K.at(x, y));
  };
  const double fraction = (radiance(lagged, u, v) - radiance(fresh_warm, u, v)) /
                          (radiance(fresh_cool, u, v) - radiance(fresh_warm, u, v));
  // Tolerance: the 14-bit ADC step is 0.2 % of the 20 K radiance difference.
  EXPECT_NEAR(fraction, std::exp(-1.0), 0.01);
  // Where the scene did not change (the wall in the bottom-right corner), neither does the lag.
  const int x = p.intrinsics.width - 2, y = p.intrinsics.height - 2;
  ASSERT_EQ(fresh_cool.temperature_K.at(x, y), fresh_warm.temperature_K.at(x, y));
  EXPECT_EQ(lagged.temperature_K.at(x, y), fresh_warm.temperature_K.at(x, y));
}

}  // namespace
}  // namespace tofir::sensors
