// Calibration of the sensor rig: per sensor its intrinsics, pose on the rig and timing. The
// renderer uses the true calibration; the detector is given a believed one (calibration_error).
#pragma once

#include <string>
#include <vector>

#include "core/camera_model.h"
#include "core/math.h"

namespace tofir::core {

struct CalibrationErrorConfig;

struct SensorCalibration {
  std::string name;   // the sensor's name in the scenario, e.g. "tof"
  std::string model;  // preset name, e.g. "sr4000"
  CameraIntrinsics intrinsics;
  Transform X_RS = Transform::Identity();  // camera (OpenCV frame) in the rig frame
  double rate_hz = 0;
  double time_offset_s = 0;
};

struct RigCalibration {
  std::vector<SensorCalibration> sensors;
  const SensorCalibration* Find(const std::string& name) const;
};

// The calibration the detector believes: every sensor but the first (the reference, normally the
// ToF camera) has its pose on the rig perturbed by the error (translation in the rig frame,
// rotation as roll/pitch/yaw about the sensor's own axes) and its time offset shifted.
RigCalibration BelievedCalibration(const RigCalibration& truth,
                                   const CalibrationErrorConfig& error);

}  // namespace tofir::core
