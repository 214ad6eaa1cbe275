#include "loop/closed_loop.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/error.h"
#include "detector/fusion/depth_clusters.h"

namespace tofir::loop {
namespace {

// The named sensor, or the first of the types listed; "" when there is none.
std::string PickSensor(const std::string& named, const std::vector<std::string>& names,
                       const std::vector<std::string>& types,
                       const std::vector<std::string>& wanted, const char* role,
                       const core::Location& where) {
  for (const std::string& type : wanted) {
    for (std::size_t i = 0; i < names.size(); ++i) {
      if (types[i] != type) continue;
      if (named.empty() || names[i] == named) return names[i];
    }
  }
  if (!named.empty()) {
    throw core::Error(where, "detector." + std::string(role) + ": '" + named +
                                 "' is not a rig sensor of type " +
                                 core::JoinWords(wanted, " or "));
  }
  return "";
}

detector::SafetyConfig SafetyFor(const LoopConfig& config, const VehicleKnowledge& vehicle) {
  detector::SafetyConfig safety = config.safety;
  safety.driver_reaction_s = vehicle.reaction_s;
  safety.brake_decel_mps2 = vehicle.brake_decel_mps2;
  return safety;
}

}  // namespace

std::unique_ptr<detector::RangeDetector> ClosedLoop::MakeRangeDetector(
    const LoopConfig& config, detector::PipelineKind kind, const core::RigCalibration& believed,
    std::optional<detector::RangeModels> models, const VehicleKnowledge& vehicle) const {
  if (!detector::UsesRange(kind)) return nullptr;
  TOFIR_CHECK(models.has_value());
  detector::RangeDetectorConfig range;
  range.prisms.min_score = config.range.min_score;
  range.prisms.nms_radius_m = config.range.nms_radius_m;
  const core::SensorCalibration* thermal = believed.Find(thermal_sensor_);
  std::optional<core::SensorCalibration> registered;
  if (kind == detector::PipelineKind::kRangeThermal && thermal != nullptr) registered = *thermal;
  return std::make_unique<detector::RangeDetector>(
      range, std::move(*models), *believed.Find(depth_sensor_), registered, vehicle.X_VR);
}

LoopSensors PickLoopSensors(const LoopConfig& config, const std::vector<std::string>& names,
                            const std::vector<std::string>& types) {
  const detector::PipelineKind kind = detector::ParsePipelineKind(config.pipeline);
  const std::string depth = PickSensor(config.depth_sensor, names, types,
                                       {"tof", "structured_light"}, "depth_sensor", config.where);
  const std::string thermal =
      PickSensor(config.thermal_sensor, names, types, {"thermal"}, "thermal_sensor", config.where);
  if (detector::UsesThermal(kind) && thermal.empty()) {
    throw core::Error(config.where, std::string("detector.pipeline ") +
                                        detector::PipelineKindName(kind) +
                                        " needs a thermal camera on the rig");
  }
  if (detector::UsesDepth(kind) && depth.empty()) {
    throw core::Error(config.where, std::string("detector.pipeline ") +
                                        detector::PipelineKindName(kind) +
                                        " needs a ToF camera or a Kinect on the rig");
  }
  if (config.ego_motion == "icp" && depth.empty()) {
    throw core::Error(config.where,
                      "detector.ego_motion icp needs a ToF camera or a Kinect on the rig");
  }
  return {depth, thermal};
}

ClosedLoop::ClosedLoop(const LoopConfig& config, const core::RigCalibration& believed,
                       const std::vector<std::string>& sensor_types,
                       const VehicleKnowledge& vehicle,
                       std::unique_ptr<detector::ThermalClassifier> classifier,
                       std::optional<detector::RangeModels> range_models)
    : config_(config),
      vehicle_(vehicle),
      tracker_(config.tracker),
      safety_(SafetyFor(config, vehicle)) {
  detector::PipelineConfig pipeline;
  pipeline.kind = detector::ParsePipelineKind(config.pipeline);
  pipeline.fusion = config.fusion;
  pipeline.clusters = config.depth_clusters;
  pipeline.ranging = config.thermal_ranging;
  std::vector<std::string> names;
  for (const core::SensorCalibration& c : believed.sensors) names.push_back(c.name);
  const LoopSensors sensors = PickLoopSensors(config, names, sensor_types);
  depth_sensor_ = sensors.depth;
  thermal_sensor_ = sensors.thermal;
  if (config.ego_motion == "icp") icp_.emplace(config.icp, vehicle.X_VR);
  const core::SensorCalibration* thermal = believed.Find(thermal_sensor_);
  pipeline_ = std::make_unique<detector::PersonPipeline>(
      pipeline, thermal ? *thermal : core::SensorCalibration{}, vehicle.X_VR,
      detector::UsesThermalRois(pipeline.kind) ? std::move(classifier) : nullptr,
      MakeRangeDetector(config, pipeline.kind, believed, std::move(range_models), vehicle));
  believed_ = believed;
  safety_.Validate();
}

LoopStep ClosedLoop::Step(const LoopInput& input) {
  using Clock = std::chrono::steady_clock;
  LoopStep step;
  step.time_s = input.time_s;
  for (const detector::OdometryReading& r : input.odometry) ego_.Add(r);
  const Clock::time_point start = Clock::now();
  step.ran = pipeline() != detector::PipelineKind::kNone && NewSourceFrames(input);
  if (!step.ran) return step;
  step.detections = Perceive(input, &step.detection_time_s);
  MatchDepthCloud(&step);
  Track(&step);
  step.processing_s = std::chrono::duration<double>(Clock::now() - start).count();
  step.latency_s = config_.latency_s
                       ? *config_.latency_s
                       : kLatencyQuantum_s * std::ceil(step.processing_s / kLatencyQuantum_s);
  step.alert_time_s = step.detection_time_s + step.latency_s;
  Assess(&step);
  return step;
}

bool ClosedLoop::NewSourceFrames(const LoopInput& input) {
  if (input.thermal != nullptr) thermal_ = *input.thermal;
  const core::SensorCalibration* depth = believed_.Find(depth_sensor_);
  depth_refreshed_ = false;
  if (input.tof != nullptr && depth != nullptr) {
    depth_ = detector::CloudFromToF(*input.tof, *depth);
    depth_refreshed_ = true;
  }
  if (input.structured_light != nullptr && depth != nullptr) {
    depth_ = detector::CloudFromDepthImage(*input.structured_light, *depth);
    depth_refreshed_ = true;
  }
  return input.thermal != nullptr || input.tof != nullptr || input.structured_light != nullptr;
}

void ClosedLoop::MatchDepthCloud(LoopStep* step) {
  using Clock = std::chrono::steady_clock;
  if (!icp_ || !depth_refreshed_) return;
  const Clock::time_point start = Clock::now();
  // Whatever may be a person may move: the step's detections and every person-sized cluster of
  // the cloud (the fusion reports a cluster only outside the thermal camera's view).
  std::vector<detector::Detection> movers = step->detections;
  for (const detector::Detection& d :
       detector::DetectDepthClusters(*depth_, vehicle_.X_VR, config_.depth_clusters)) {
    movers.push_back(d);
  }
  icp_->Add(*depth_, movers, ego_);
  step->icp_s = std::chrono::duration<double>(Clock::now() - start).count();
}

detector::Pose2 ClosedLoop::EgoPoseAt(double time_s) const {
  return icp_ ? icp_->PoseAt(time_s, ego_) : ego_.PoseAt(time_s);
}

std::vector<detector::Detection> ClosedLoop::Perceive(const LoopInput& input,
                                                      double* detection_time_s) {
  // The newest frame of each source, the older one only while recent enough.
  const double newest =
      std::max(thermal_ ? thermal_->time_s : -1e300, depth_ ? depth_->time_s : -1e300);
  detector::PerceptionFrames frames;
  if (thermal_ && newest - thermal_->time_s <= kMaxFrameAge_s) frames.thermal = &*thermal_;
  if (depth_ && newest - depth_->time_s <= kMaxFrameAge_s) frames.depth = &*depth_;
  *detection_time_s = std::max(input.time_s, newest);
  return pipeline_->Detect(frames);
}

void ClosedLoop::Track(LoopStep* step) {
  step->ego = EgoPoseAt(step->detection_time_s);
  const core::Transform X_OR = step->ego.X_OV() * vehicle_.X_VR;
  for (const detector::Detection& d : step->detections) {
    step->detections_O.push_back(detector::ToGround(d, X_OR));
  }
  tracker_.Update(step->detection_time_s, step->detections_O);
  const core::Transform X_VO = step->ego.X_OV().inverse();
  const Eigen::Matrix2d R_VO = X_VO.linear().topLeftCorner<2, 2>();
  for (const detector::Track& t : tracker_.tracks()) {
    LoopTrack lt;
    lt.track = t;
    lt.in_vehicle.id = t.id;
    lt.in_vehicle.position_m = (X_VO * core::Vec3(t.state(0), t.state(1), 0)).head<2>();
    lt.in_vehicle.velocity_mps = R_VO * t.state.tail<2>();
    lt.in_vehicle.covariance_m2 = R_VO * t.covariance.topLeftCorner<2, 2>() * R_VO.transpose();
    lt.in_vehicle.confirmed = t.confirmed;
    step->tracks.push_back(lt);
  }
}

void ClosedLoop::Assess(LoopStep* step) {
  const detector::OdometryReading odometry = ego_.latest();
  detector::VehicleMotion motion;
  motion.speed_mps = odometry.speed_mps;  // signed: reversing is assessed behind the vehicle
  motion.yaw_rate_rps = odometry.yaw_rate_rps;
  detector::SafetyConfig safety = safety_;
  safety.detect_latency_s = step->latency_s;
  std::vector<detector::VehicleTrack> tracks;
  for (const LoopTrack& t : step->tracks) tracks.push_back(t.in_vehicle);
  step->assessment = detector::AssessCollisions(motion, vehicle_.geometry, safety, tracks);
}

}  // namespace tofir::loop
