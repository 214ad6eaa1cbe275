#include "sensor_models/rig/rig.h"

#include "core/error.h"
#include "core/limits.h"

namespace tofir::sensors {

core::Transform SensorPoseOnRig(const core::SensorConfig& sensor) {
  core::Transform X_RS = core::Transform::Identity();
  X_RS.linear() = core::RotationFromRpyDeg(sensor.rpy_deg) * core::R_BodyCamera();
  X_RS.translation() = sensor.pose_m;
  return X_RS;
}

namespace {

std::vector<SensorPreset> LoadPresets(const core::Scenario& scenario) {
  if (scenario.rig.mount == "vehicle" && !scenario.vehicle) {
    throw core::Error(scenario.rig.where,
                      "rig.mount is 'vehicle' but the scenario has no vehicle; add a vehicle "
                      "or use mount: world");
  }
  std::vector<SensorPreset> presets;
  int64_t pixels = 0;
  for (const core::SensorConfig& s : scenario.rig.sensors) {
    presets.push_back(PresetForSensor(s));
    pixels += int64_t{presets.back().intrinsics.width} * presets.back().intrinsics.height;
  }
  // Each sensor's ray tables and images scale with its pixels: the rig's sum is bounded too.
  if (pixels > core::kMaxRigPixels) {
    throw core::Error(scenario.rig.where, "rig.sensors have " + std::to_string(pixels) +
                                              " pixels together, more than the limit of " +
                                              std::to_string(core::kMaxRigPixels) +
                                              " (8 Mpx; docs/scenario.md \"Limits\")");
  }
  return presets;
}

}  // namespace

Rig::Rig(const core::Scenario& scenario) : Rig(scenario.rig, LoadPresets(scenario)) {}

Rig::Rig(const core::RigConfig& config, std::vector<SensorPreset> presets)
    : presets_(std::move(presets)),
      X_MR_(core::MakeTransform(config.pose_m, config.rpy_deg)),
      on_vehicle_(config.mount == "vehicle") {
  TOFIR_CHECK(presets_.size() == config.sensors.size());
  for (std::size_t i = 0; i < presets_.size(); ++i) {
    const core::SensorConfig& s = config.sensors[i];
    core::SensorCalibration c;
    c.name = s.name;
    c.model = presets_[i].model;
    c.intrinsics = presets_[i].intrinsics;
    c.X_RS = SensorPoseOnRig(s);
    c.rate_hz = presets_[i].rate_hz;
    c.time_offset_s = presets_[i].time_offset_s;
    calibration_.sensors.push_back(c);
  }
}

int Rig::Find(const std::string& name) const {
  for (int i = 0; i < size(); ++i) {
    if (calibration_.sensors[i].name == name) return i;
  }
  return -1;
}

core::Transform Rig::X_WR(const scenes::World& /*world*/, const scenes::WorldPose& pose) const {
  if (!on_vehicle_) return X_MR_;
  return pose.X_WV * X_MR_;
}

core::Transform Rig::X_WS(const scenes::World& world, const scenes::WorldPose& pose,
                          int index) const {
  TOFIR_CHECK(index >= 0 && index < size());
  return X_WR(world, pose) * calibration_.sensors[index].X_RS;
}

core::Transform Rig::X_WS(const scenes::World& world, const scenes::PoseSource& poses,
                          double time_s, int index) const {
  return X_WS(world, poses.PoseAt(time_s), index);
}

}  // namespace tofir::sensors
