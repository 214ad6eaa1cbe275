// The sensor rig (docs/calibration.md): where each sensor sits on the rig, where the
// rig sits in the world at a given time, and the true calibration the renderer uses.
//
// Frames: the rig frame R is a body frame (x forward, y left, z up) placed by
// MakeTransform(rig.pose_m, rig.rpy_deg) in the vehicle frame (x forward, z up, origin on the
// floor; docs/scenario.md) when rig.mount is `vehicle`, so X_WR(t) = X_WV(t) * X_VR, or in the
// world frame when it is `world`. (World::X_VMount, the vehicle model's own mount point, is not
// added: the scenario's rig.pose_m already says where on the vehicle the rig sits.) Each
// sensor's pose_m/rpy_deg place a body frame looking along its +x on the rig; the sensor's camera
// frame S follows OpenCV (x right, y down, z forward), so
// X_RS = [RotationFromRpyDeg(rpy_deg) * R_BodyCamera(), pose_m], and X_WS = X_WR * X_RS.
#pragma once

#include <string>
#include <vector>

#include "core/calibration.h"
#include "core/scenario.h"
#include "scenes/world/world.h"
#include "sensor_models/rig/sensor_preset.h"

namespace tofir::sensors {

// X_RS of one scenario sensor (camera frame in the rig frame).
core::Transform SensorPoseOnRig(const core::SensorConfig& sensor);

class Rig {
 public:
  // Loads every sensor's preset (with overrides) and builds the true calibration. Errors (unknown
  // model, bad override, rig on a vehicle the scenario does not have) are core::Error at the
  // scenario's location.
  explicit Rig(const core::Scenario& scenario);
  // From a rig config and presets already loaded (one per sensor, in order).
  Rig(const core::RigConfig& config, std::vector<SensorPreset> presets);

  const core::RigCalibration& calibration() const { return calibration_; }
  const std::vector<SensorPreset>& presets() const { return presets_; }
  int size() const { return static_cast<int>(presets_.size()); }
  // Index of the sensor with this name, or -1.
  int Find(const std::string& name) const;
  bool on_vehicle() const { return on_vehicle_; }
  // The rig in its mount's frame: the vehicle's when on_vehicle(), else the world's.
  const core::Transform& X_MR() const { return X_MR_; }

  // The rig in the world for one pose of the world (pose.X_WV * X_VR when on the vehicle).
  core::Transform X_WR(const scenes::World& world, const scenes::WorldPose& pose) const;
  // Sensor `index`'s camera frame in the world: X_WR * X_RS.
  core::Transform X_WS(const scenes::World& world, const scenes::WorldPose& pose, int index) const;
  core::Transform X_WS(const scenes::World& world, const scenes::PoseSource& poses, double time_s,
                       int index) const;

 private:
  core::RigCalibration calibration_;
  std::vector<SensorPreset> presets_;
  core::Transform X_MR_ = core::Transform::Identity();  // rig in its mount (vehicle or world)
  bool on_vehicle_ = false;
};

}  // namespace tofir::sensors
