#include "core/calibration.h"

namespace tofir::core {

const SensorCalibration* RigCalibration::Find(const std::string& name) const {
  for (const auto& s : sensors) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

}  // namespace tofir::core
