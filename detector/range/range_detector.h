// The range + IR person detector (docs/range_detector.md), after the Stanford detector: on one
// ToF frame (organised points in its camera frame) and, for the shape+ir models, the thermal
// frame through the believed registration:
//   1. flying pixels dropped (flying_pixels.h);
//   2. row and column segments (scan_segments.h);
//   3. each segment's features (segment_features.h) and probability from the classifier of its
//      elevation band (segment_classifier.h);
//   4-6. point probabilities, person-sized prisms scored by the second layer (a logistic
//      regression over prism features) or, without one, by the first layer's mean point
//      probability, non-maximum suppression (prism_layer.h).
// Detections are in the rig frame like every pipeline's (detection.h).
#pragma once

#include <optional>
#include <vector>

#include "core/calibration.h"
#include "core/image.h"
#include "core/thermal_frame.h"
#include "detector/detection.h"
#include "detector/range/flying_pixels.h"
#include "detector/range/prism_classifier.h"
#include "detector/range/prism_layer.h"
#include "detector/range/scan_segments.h"
#include "detector/range/segment_classifier.h"

namespace tofir::detector {

struct RangeDetectorConfig {
  FlyingPixelConfig flying_pixels;
  ScanSegmentConfig segments;
  PrismConfig prisms;
  double floor_sigma_m = 0.05;  // added in quadrature to a detection's spread on each axis
};

// Everything one frame's detection computed, for training and evaluation.
struct RangeFrameResult {
  std::vector<ScanSegment> segments;
  std::vector<Eigen::VectorXd> features;  // per segment
  std::vector<double> heights_m;          // per segment: centroid above the floor
  std::vector<double> probabilities;      // per segment
  ScoredPoints points;
  // Every candidate prism, scored, in CandidatePrisms' order; without a second layer they carry
  // the layered features (the paper's are their first ten), for training one.
  std::vector<Prism> candidates;
  std::vector<Prism> prisms;  // after suppression, by descending score
  std::vector<Detection> detections;
};

class RangeDetector {
 public:
  // `tof`, `thermal`: believed calibrations (thermal only for shape+ir models); X_VR the rig's
  // mounting; `second_layer` null: the first layer scores the prisms.
  RangeDetector(RangeDetectorConfig config, SegmentClassifier segments,
                std::optional<PrismClassifier> second_layer, core::SensorCalibration tof,
                std::optional<core::SensorCalibration> thermal, core::Transform X_VR);

  // points_C: the ToF frame's points (H x W x 3, NaN invalid); `thermal` required for shape+ir.
  RangeFrameResult Run(const core::ImageF& points_C, double time_s,
                       const core::ThermalFrame* thermal) const;
  std::vector<Detection> Detect(const core::ImageF& points_C, double time_s,
                                const core::ThermalFrame* thermal) const {
    return Run(points_C, time_s, thermal).detections;
  }

 private:
  RangeDetectorConfig config_;
  SegmentClassifier classifier_;
  std::optional<PrismClassifier> second_layer_;
  core::SensorCalibration tof_;
  std::optional<core::SensorCalibration> thermal_;
  core::Transform X_VR_;
};

}  // namespace tofir::detector
