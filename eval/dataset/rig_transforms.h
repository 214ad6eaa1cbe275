// rig.json (docs/dataset.md): the rig's sensor extrinsics as plain JSON, one transform per sensor
// from the rig frame (parent) to the sensor's camera frame (child; OpenCV axes, the ROS optical
// frame: x right, y down, z forward), with translation, quaternion and the 4 x 4 matrix, for the
// true and the believed calibration.
#pragma once

#include <nlohmann/json.hpp>

#include "core/calibration.h"

namespace tofir::eval {

// Version of rig.json's layout.
constexpr int kRigTransformsVersion = 1;

nlohmann::json RigTransformsJson(const core::RigCalibration& truth,
                                 const core::RigCalibration& believed);

}  // namespace tofir::eval
