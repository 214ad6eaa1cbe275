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
#include <string>
#include <vector>

#include "core/config_schema.h"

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

// The flying-pixel threshold is the segment classifier's (the one its training used).
struct RangeDetectorConfig {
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

// The trained models a detector runs: the segment classifier and, optionally, a second layer.
struct RangeModels {
  SegmentClassifier segments;
  std::optional<PrismClassifier> prisms;
};

// The scenario's detector.range section (core/config_schema.h): which trained models the loop
// pipelines `range` (shape) and `range+thermal` (shape+ir) run, and the detection settings.
struct RangeSettings {
  std::string second_layer = "layered";  // none | paper | layered
  double min_score = PrismConfig{}.min_score;
  double nms_radius_m = PrismConfig{}.nms_radius_m;
  core::Location where;

  static const std::vector<std::string>& SecondLayerNames();  // none, paper, layered
  template <class V>
  void Visit(V* v) {
    v->Word("second_layer", &second_layer, SecondLayerNames(),
            "which prism scores the detections: the first layer's mean point probability "
            "(none), or the second layer with the paper's or the layered features");
    v->Number("min_score", &min_score, "—", core::Range::Closed(0, 1),
              "prisms scoring at least this are detections");
    v->Number("nms_radius_m", &nms_radius_m, "m", core::Range::Closed(0, 10),
              "a weaker prism this close to a kept one is dropped");
  }
  std::optional<core::ConfigProblem> CrossKeyProblem() const { return std::nullopt; }
  // Where the models of a depth camera type lie: a ToF camera's (`tof`) in models_dir itself,
  // another type's (`structured_light`: the Kinect) in models_dir/<type>.
  static std::string ModelsFolder(const std::string& models_dir,
                                  const std::string& depth_sensor_type);
  // The model files in `models_dir` for a feature set:
  //   range_<shape|shape_ir>.yml.gz, range_prisms_<paper|layered>_<shape|shape_ir>.yml.gz.
  std::string SegmentModelPath(const std::string& models_dir, RangeFeatureSet set) const;
  std::string PrismModelPath(const std::string& models_dir, RangeFeatureSet set) const;
  // The models (the second layer unless `none`); core::Error naming a missing or bad file.
  RangeModels Load(const std::string& models_dir, RangeFeatureSet set) const;
};

class RangeDetector {
 public:
  // `tof`, `thermal`: believed calibrations (thermal only for shape+ir models); X_VR the rig's
  // mounting; `second_layer` null: the first layer scores the prisms.
  RangeDetector(RangeDetectorConfig config, SegmentClassifier segments,
                std::optional<PrismClassifier> second_layer, core::SensorCalibration tof,
                std::optional<core::SensorCalibration> thermal, core::Transform X_VR);
  RangeDetector(RangeDetectorConfig config, RangeModels models, core::SensorCalibration tof,
                std::optional<core::SensorCalibration> thermal, core::Transform X_VR)
      : RangeDetector(config, std::move(models.segments), std::move(models.prisms), std::move(tof),
                      std::move(thermal), X_VR) {}

  // points_C: the ToF frame's points (H x W x 3, NaN invalid); `thermal`: the thermal frame for
  // shape+ir models (null, e.g. before the first one: the infrared features are all 0).
  RangeFrameResult Run(const core::ImageF& points_C, double time_s,
                       const core::ThermalFrame* thermal) const;
  // The same into `result`, whose buffers a sequence of frames reuses.
  void Run(const core::ImageF& points_C, double time_s, const core::ThermalFrame* thermal,
           RangeFrameResult* result) const;
  // Run's detections, with the frame's buffers reused from one call to the next on each thread.
  std::vector<Detection> Detect(const core::ImageF& points_C, double time_s,
                                const core::ThermalFrame* thermal) const;

 private:
  RangeDetectorConfig config_;
  SegmentClassifier classifier_;
  std::optional<PrismClassifier> second_layer_;
  core::SensorCalibration tof_;
  std::optional<core::SensorCalibration> thermal_;
  core::Transform X_VR_;
};

}  // namespace tofir::detector
