// The thermal-only path (`--detector thermal`, docs/closed_loop.md): a person ROI's range from
// where its feet meet the floor. The ray through the bottom centre of the ROI's box, through the
// believed calibration and the rig's mounting X_VR, meets the floor z = 0 of the vehicle frame
// (a flat floor: the assumption this path rests on). The detection is placed half a person's
// height (0.9 m) above that point. Its uncertainty: the foot row is known to ±foot_sigma_px
// (cool boots, the opening of the segmentation), which moves the floor point along the ray by
// what the two rows v ± foot_sigma_px give; across, half the box width.
// No detection for a box that touches the image's bottom edge (the feet are cut off) or whose
// foot ray does not point below the horizon.
#pragma once

#include <optional>

#include "core/calibration.h"
#include "core/config_schema.h"
#include "detector/detection.h"
#include "detector/thermal/thermal_detector.h"

namespace tofir::detector {

// The scenario's detector.thermal_ranging section (core/config_schema.h).
struct GroundRangingConfig {
  double foot_sigma_px = 1.5;
  double max_range_m = 40;
  core::Location where;

  template <class V>
  void Visit(V* v) {
    v->Number("foot_sigma_px", &foot_sigma_px, "px", core::Range::Closed(0, 50),
              "uncertainty of an ROI's foot row");
    v->Number("max_range_m", &max_range_m, "m", core::Range{0, 200, true, false},
              "floor points farther ahead are dropped");
  }
  std::optional<core::ConfigProblem> CrossKeyProblem() const { return std::nullopt; }
  void Validate() const;
};

// The horizontal range from the rig to where the ROI's foot row meets the floor, without the
// max_range_m limit (what the fusion checks a depth position against); none when the feet are
// cut off or the foot ray does not meet the floor.
std::optional<double> FootPointRange_m(const ThermalDetection& roi,
                                       const core::SensorCalibration& thermal,
                                       const core::Transform& X_VR);

std::optional<Detection> RangeFromFootPoint(const ThermalDetection& roi, double time_s,
                                            const core::SensorCalibration& thermal,
                                            const core::Transform& X_VR,
                                            const GroundRangingConfig& config);

}  // namespace tofir::detector
