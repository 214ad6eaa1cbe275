// calibration.yaml of a frame or dataset: OpenCV FileStorage (YAML) with its format and version,
// then per sensor K,
// distortion, R and t of the camera in the rig frame (true and believed), image size, rate and
// time offset. Readable with cv::FileStorage (docs/dataset.md); ReadCalibrationFile reads it back.
#pragma once

#include <string>
#include <vector>

#include "core/calibration.h"

namespace tofir::eval {

std::string CalibrationYaml(const core::RigCalibration& truth,
                            const core::RigCalibration& believed);
void WriteCalibrationFile(const std::string& path, const core::RigCalibration& truth,
                          const core::RigCalibration& believed);
// The calibration files of a frame or dataset folder: calibration.yaml, rig.json (rig_transforms.h)
// and per sensor <sensor>_camera_info.yaml of the true calibration (camera_info.h). Returns their
// names relative to `dir`.
std::vector<std::string> WriteCalibrationFiles(const std::string& dir,
                                               const core::RigCalibration& truth,
                                               const core::RigCalibration& believed);

// One of the two calibrations of a calibration.yaml (`which`: "true" or "believed"), sensors in
// the order of its `sensors` list. Strict: core::Error naming the file and the key path for a
// missing or malformed key ("believed.tof.K: missing"), a K that is not a pinhole matrix
// [fx 0 cx; 0 fy cy; 0 0 1] or an R that is not a rotation (to 1e-9).
core::RigCalibration ReadCalibrationFile(const std::string& path,
                                         const std::string& which = "believed");

}  // namespace tofir::eval
