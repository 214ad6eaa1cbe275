// The person-detection pipelines the closed loop runs (docs/closed_loop.md "Pipelines"), each a
// function of the newest sensor frames and the believed calibration only:
//   thermal  thermal ROIs classified as people (detector/thermal/), ranged from their foot
//            point on the floor (fusion/ground_plane_ranging.h);
//   depth    person-sized clusters in the depth sensor's points (fusion/depth_clusters.h);
//   fusion   thermal ROIs classified as people, placed in 3D by the depth sensor's points
//            (fusion/thermal_depth_fusion.h) where that range agrees with the ROI's foot point;
//            an ROI the depth sensor does not cover (too far, outside its view) or whose depth
//            range disagrees (a ToF reading beyond its unambiguous range wraps; an occluder) is
//            ranged from its foot point; and depth clusters outside the thermal camera's view
//            (the thermal camera's 25° lose a crossing person first), so that the depth
//            sensor's wider view still counts where the thermal camera is blind;
//   range           the range detector of the Stanford paper on the ToF camera's points,
//                   shape features only (detector/range/range_detector.h);
//   range+thermal   the same with infrared features through the registered thermal camera.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/calibration.h"
#include "core/thermal_frame.h"
#include "detector/detection.h"
#include "detector/fusion/depth_cloud.h"
#include "detector/fusion/depth_clusters.h"
#include "detector/fusion/ground_plane_ranging.h"
#include "detector/fusion/thermal_depth_fusion.h"
#include "detector/range/range_detector.h"
#include "detector/thermal/thermal_detector.h"

namespace tofir::detector {

enum class PipelineKind { kNone, kThermal, kDepth, kFusion, kRange, kRangeThermal };
// "none" | "thermal" | "depth" | "fusion" | "range" | "range+thermal".
const std::vector<std::string>& PipelineKindNames();
PipelineKind ParsePipelineKind(const std::string& name);
const char* PipelineKindName(PipelineKind kind);
// Whether the pipeline reads the thermal camera (thermal, fusion, range+thermal), classifies
// thermal ROIs (thermal, fusion), reads a depth sensor (depth, fusion, range, range+thermal) or
// runs the range detector, which needs a ToF camera (range, range+thermal).
bool UsesThermal(PipelineKind kind);
bool UsesThermalRois(PipelineKind kind);
bool UsesDepth(PipelineKind kind);
bool UsesRange(PipelineKind kind);

struct PipelineConfig {
  PipelineKind kind = PipelineKind::kNone;
  FusionConfig fusion;
  DepthClusterConfig clusters;
  GroundRangingConfig ranging;
  SegmentationConfig segmentation;
  void Validate() const;
};

// The newest frames a pipeline step sees (null: none of that sensor yet).
struct PerceptionFrames {
  const core::ThermalFrame* thermal = nullptr;
  const DepthCloud* depth = nullptr;
};

class PersonPipeline {
 public:
  // `thermal` is the thermal camera's believed calibration (unused by `depth`); X_VR the rig's
  // mounting on the vehicle; the classifier decides person / not per thermal ROI (required when
  // UsesThermalRois, else may be null); `range` runs the range pipelines (required when
  // UsesRange).
  PersonPipeline(PipelineConfig config, core::SensorCalibration thermal, core::Transform X_VR,
                 std::unique_ptr<ThermalClassifier> classifier,
                 std::unique_ptr<RangeDetector> range = nullptr);

  std::vector<Detection> Detect(const PerceptionFrames& frames) const;
  const PipelineConfig& config() const { return config_; }

 private:
  std::vector<Detection> DetectThermal(const core::ThermalFrame& frame) const;
  std::vector<Detection> DetectFusion(const core::ThermalFrame& frame,
                                      const DepthCloud& cloud) const;
  bool InThermalView(const core::Vec3& p_R) const;
  // Whether a depth-placed detection's horizontal range from the rig agrees with the foot
  // point's (fusion.range_check_fraction, range_check_min_m).
  bool RangesAgree(const Detection& depth, double foot_range_m) const;

  PipelineConfig config_;
  core::SensorCalibration thermal_;
  core::Transform X_VR_;
  std::unique_ptr<ThermalDetector> thermal_detector_;
  std::unique_ptr<RangeDetector> range_;
};

}  // namespace tofir::detector
