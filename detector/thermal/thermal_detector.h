// The thermal ROI pipeline of Dickens et al. end to end: segmentation (thermal_segmentation.h),
// one classifier per ROI (thermal_classifier.h), a decision per ROI.
#pragma once

#include <memory>
#include <vector>

#include "detector/thermal/thermal_classifier.h"
#include "detector/thermal/thermal_segmentation.h"

namespace tofir::detector {

struct ThermalDetection {
  cv::Rect box;  // ROI box in thermal image pixels
  int area_px = 0;
  double score = 0;  // the classifier's score
  bool person = false;
};

class ThermalDetector {
 public:
  ThermalDetector(SegmentationConfig config, std::unique_ptr<ThermalClassifier> classifier);

  // Every ROI of the frame with its decision, in segmentation order.
  std::vector<ThermalDetection> Detect(const core::ThermalFrame& frame) const;
  std::vector<ThermalDetection> Detect(const ThermalIntensity& intensity) const;

  const SegmentationConfig& config() const { return config_; }
  const ThermalClassifier& classifier() const { return *classifier_; }

 private:
  SegmentationConfig config_;
  std::unique_ptr<ThermalClassifier> classifier_;
};

}  // namespace tofir::detector
