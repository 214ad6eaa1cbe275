// calibration.yaml of a frame or dataset: OpenCV FileStorage (YAML) with, per sensor, K,
// distortion, R and t of the camera in the rig frame (true and believed), image size, rate and
// time offset. Readable with cv::FileStorage (docs/dataset.md).
#pragma once

#include <string>

#include "core/calibration.h"

namespace tofir::eval {

std::string CalibrationYaml(const core::RigCalibration& truth,
                            const core::RigCalibration& believed);
void WriteCalibrationFile(const std::string& path, const core::RigCalibration& truth,
                          const core::RigCalibration& believed);

}  // namespace tofir::eval
