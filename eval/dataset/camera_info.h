// <sensor>_camera_info.yaml (docs/dataset.md): one sensor's calibration in the layout of ROS's
// camera_calibration_parsers (image size, camera_matrix, plumb_bob distortion, rectification and
// projection matrix), plain YAML that yaml-cpp, PyYAML and camera_info_manager read.
#pragma once

#include <string>

#include "core/calibration.h"

namespace tofir::eval {

// The camera_info of a sensor: K, D = (k1 k2 p1 p2 k3), R = identity (a monocular camera is not
// rectified against another one; the rig extrinsics are in rig.json) and P = [K | 0] (the
// rectified image keeps the intrinsics).
std::string CameraInfoYaml(const core::SensorCalibration& sensor);

// "<sensor>_camera_info.yaml".
std::string CameraInfoFileName(const std::string& sensor);

}  // namespace tofir::eval
