// One closed-loop step (docs/closed_loop.md, docs/architecture.md "One closed-loop step"): the
// sensor frames that exposed in a time-line frame and the odometry since the last step go in;
// detections, tracks, the collision assessment and the alert to raise come out.
//
//   frames + believed calibration --PersonPipeline--> detections (rig frame)
//   --X_VR, ego pose (dead-reckoned, or ICP of the depth clouds)--> ground detections
//   (odometry frame O) --PersonTracker--> tracks
//   --pose at the frame time--> tracks in the vehicle frame --AssessCollisions--> alert level
//   --latency--> alert time for sim::Simulator::RaiseAlert
//
// The loop sees what the vehicle's computer would: sensor frames, the believed calibration, the
// rig's mounting on the vehicle, the vehicle's size and braking, and its odometry; never ground
// truth. The pipeline runs when a frame of one of its sources arrives, with the newest frame of
// the other source when it is at most kMaxFrameAge_s older.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "core/calibration.h"
#include "core/depth_frame.h"
#include "core/thermal_frame.h"
#include "core/tof_frame.h"
#include "detector/ego/dead_reckoning.h"
#include "detector/ego/icp_odometry.h"
#include "detector/person_pipeline.h"
#include "detector/safety/collision_assessment.h"
#include "detector/tracking/person_tracker.h"
#include "loop/loop_config.h"

namespace tofir::loop {

// What the loop knows of its own vehicle.
struct VehicleKnowledge {
  core::Transform X_VR = core::Transform::Identity();  // the rig on the vehicle
  detector::VehicleGeometry geometry;
  double reaction_s = 1.0;        // the driver's
  double brake_decel_mps2 = 3.0;  // full braking
};

// The frames of one time-line frame (null: that source did not expose in it).
struct LoopInput {
  double time_s = 0;  // the time-line frame's time
  const core::ThermalFrame* thermal = nullptr;
  const core::ToFFrame* tof = nullptr;
  const core::StructuredLightFrame* structured_light = nullptr;
  std::vector<detector::OdometryReading> odometry;  // readings since the previous step
};

// The rig sensors the loop reads: the configured (or first) depth and thermal sensors, "" where
// the rig has none. core::Error at the detector section when the pipeline needs a
// sensor the rig lacks or a configured name is not a sensor of the right type. `names` and
// `types` are the rig's sensors in order (types as the presets name them).
struct LoopSensors {
  std::string depth, thermal;
};
LoopSensors PickLoopSensors(const LoopConfig& config, const std::vector<std::string>& names,
                            const std::vector<std::string>& types);

// A track in both frames: the tracker's (odometry frame) and the vehicle frame at the step.
struct LoopTrack {
  detector::Track track;
  detector::VehicleTrack in_vehicle;
};

struct LoopStep {
  double time_s = 0;
  bool ran = false;             // the pipeline ran (a source frame arrived)
  double detection_time_s = 0;  // the newest exposure the step used
  double latency_s = 0;         // exposure to alert
  double alert_time_s = 0;      // detection_time_s + latency_s
  double processing_s = 0;      // wall time of pipeline, ICP, tracker, assessment (not in outputs)
  std::optional<double> icp_s;  // wall time of the ICP when a depth cloud was matched (same)
  std::vector<detector::Detection> detections;          // rig frame
  std::vector<detector::GroundDetection> detections_O;  // odometry frame
  std::vector<LoopTrack> tracks;
  detector::CollisionAssessment assessment;
  detector::Pose2 ego;  // the vehicle pose at detection_time_s (detector.ego_motion's)
};

class ClosedLoop {
 public:
  static constexpr double kMaxFrameAge_s = 0.1;
  static constexpr double kLatencyQuantum_s = 0.05;

  // `believed`: the calibration the detector is given; `classifier`: the thermal ROI classifier
  // (may be null unless the pipeline classifies thermal ROIs); `range_models`: the range
  // pipelines' trained models (required for range and range+thermal). core::Error when the
  // configured sensors are missing.
  ClosedLoop(const LoopConfig& config, const core::RigCalibration& believed,
             const std::vector<std::string>& sensor_types, const VehicleKnowledge& vehicle,
             std::unique_ptr<detector::ThermalClassifier> classifier,
             std::optional<detector::RangeModels> range_models = std::nullopt);

  LoopStep Step(const LoopInput& input);

  detector::PipelineKind pipeline() const { return pipeline_->config().kind; }
  const std::string& depth_sensor() const { return depth_sensor_; }
  const std::string& thermal_sensor() const { return thermal_sensor_; }
  const detector::DeadReckoning& ego() const { return ego_; }
  // The scan matching; null unless detector.ego_motion is icp.
  const detector::IcpOdometry* icp() const { return icp_ ? &*icp_ : nullptr; }
  // The vehicle pose the tracker uses at time_s.
  detector::Pose2 EgoPoseAt(double time_s) const;

 private:
  // The range pipelines' detector (null for the others), on the loop's depth sensor.
  std::unique_ptr<detector::RangeDetector> MakeRangeDetector(
      const LoopConfig& config, detector::PipelineKind kind, const core::RigCalibration& believed,
      std::optional<detector::RangeModels> models, const VehicleKnowledge& vehicle) const;
  bool NewSourceFrames(const LoopInput& input);
  void MatchDepthCloud(LoopStep* step);
  std::vector<detector::Detection> Perceive(const LoopInput& input, double* detection_time_s);
  void Track(LoopStep* step);
  void Assess(LoopStep* step);

  LoopConfig config_;
  core::RigCalibration believed_;
  VehicleKnowledge vehicle_;
  std::string depth_sensor_, thermal_sensor_;
  std::unique_ptr<detector::PersonPipeline> pipeline_;
  detector::PersonTracker tracker_;
  detector::DeadReckoning ego_;
  std::optional<detector::IcpOdometry> icp_;
  detector::SafetyConfig safety_;
  std::optional<core::ThermalFrame> thermal_;  // the newest of each source
  std::optional<detector::DepthCloud> depth_;
  bool depth_refreshed_ = false;  // depth_ came from this step's input
};

}  // namespace tofir::loop
