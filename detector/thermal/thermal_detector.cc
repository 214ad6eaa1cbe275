#include "detector/thermal/thermal_detector.h"

#include "core/error.h"
#include "detector/thermal/thermal_roi.h"

namespace tofir::detector {

ThermalDetector::ThermalDetector(SegmentationConfig config,
                                 std::unique_ptr<ThermalClassifier> classifier)
    : config_(config), classifier_(std::move(classifier)) {
  config_.Validate();
  TOFIR_CHECK(classifier_ != nullptr);
}

std::vector<ThermalDetection> ThermalDetector::Detect(const core::ThermalFrame& frame) const {
  return Detect(MakeIntensity(frame, config_));
}

std::vector<ThermalDetection> ThermalDetector::Detect(const ThermalIntensity& intensity) const {
  std::vector<ThermalDetection> detections;
  for (const Roi& roi : Segment(intensity, config_)) {
    const RoiSample sample = MakeRoiSample(intensity, roi);
    ThermalDetection d;
    d.box = roi.box;
    d.area_px = roi.area_px;
    d.score = classifier_->Score(sample);
    d.person = d.score > classifier_->threshold();
    detections.push_back(d);
  }
  return detections;
}

}  // namespace tofir::detector
