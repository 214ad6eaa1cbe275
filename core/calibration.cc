#include "core/calibration.h"

#include "core/scenario.h"

namespace tofir::core {

const SensorCalibration* RigCalibration::Find(const std::string& name) const {
  for (const auto& s : sensors) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

RigCalibration BelievedCalibration(const RigCalibration& truth,
                                   const CalibrationErrorConfig& error) {
  RigCalibration believed = truth;
  for (std::size_t i = 1; i < believed.sensors.size(); ++i) {
    SensorCalibration& s = believed.sensors[i];
    s.X_RS.translation() += error.translation_m;
    s.X_RS.linear() = s.X_RS.linear() * RotationFromRpyDeg(error.rotation_deg);
    s.time_offset_s += error.time_s;
  }
  return believed;
}

}  // namespace tofir::core
