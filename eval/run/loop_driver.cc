#include "eval/run/loop_driver.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "core/error.h"
#include "core/paths.h"
#include "detector/thermal/thermal_classifier.h"
#include "eval/dataset/labels.h"
#include "io/atomic_file.h"
#include "loop/intervention_controller.h"
#include "loop/step_json.h"

namespace tofir::eval {
namespace {

namespace fs = std::filesystem;

constexpr detector::AlertLevel kNoAlert = detector::AlertLevel::kNone;

sim::AlertLevel ToSimAlert(detector::AlertLevel level) {
  switch (level) {
    case detector::AlertLevel::kNone:
      return sim::AlertLevel::kNone;
    case detector::AlertLevel::kAwareness:
      return sim::AlertLevel::kAwareness;
    case detector::AlertLevel::kWarning:
      return sim::AlertLevel::kAdvisory;
    case detector::AlertLevel::kIntervention:
      return sim::AlertLevel::kIntervention;
  }
  return sim::AlertLevel::kNone;
}

// What the vehicle's computer knows of its own vehicle: the rig's mounting, the vehicle's
// outline (its posed parts' box at rest), the driver's reaction and full braking.
loop::VehicleKnowledge KnowledgeOf(const ScenarioSession& session, const scenes::WorldPose& pose) {
  const core::Scenario& s = session.scenario();
  if (!s.vehicle || !session.rig().on_vehicle()) {
    throw core::Error(s.rig.where,
                      "the closed loop (detector.pipeline, --detector) needs a vehicle with the "
                      "rig on it (rig.mount: vehicle)");
  }
  loop::VehicleKnowledge k;
  k.X_VR = core::MakeTransform(s.rig.pose_m, s.rig.rpy_deg);
  const scenes::World& world = session.world();
  const scenes::Bounds outline = VehicleOutline(world, pose);
  // The bumpers ahead of and behind the rear axle (a body entirely ahead of it has none behind).
  k.geometry.front_m = std::max(0.0, outline.hi.x());
  k.geometry.rear_m = std::max(0.0, -outline.lo.x());
  k.geometry.width_m = outline.hi.y() - outline.lo.y();
  k.reaction_s = s.vehicle->reaction_s;
  // What the brakes reach: the tyres slide beyond friction g (sim/simulator.h).
  k.brake_decel_mps2 =
      std::min(s.vehicle->brake_decel_mps2, s.vehicle->friction * core::kGravity_mps2);
  return k;
}

std::vector<std::string> SensorTypes(const sensors::Rig& rig) {
  std::vector<std::string> types;
  for (const sensors::SensorPreset& p : rig.presets()) types.push_back(p.type);
  return types;
}

std::unique_ptr<detector::ThermalClassifier> LoadLoopClassifier(const loop::LoopConfig& config) {
  if (!detector::UsesThermalRois(detector::ParsePipelineKind(config.pipeline))) return nullptr;
  return detector::LoadClassifier(
      (fs::path(core::AssetsDir()) / "models" / (config.classifier + detector::kModelFileSuffix))
          .string());
}

// The range pipelines' models of assets/models (docs/range_detector.md): shape for range,
// shape+ir for range+thermal, from the folder of the depth sensor's type.
std::optional<detector::RangeModels> LoadRangeModels(const loop::LoopConfig& config,
                                                     const sensors::Rig& rig) {
  const detector::PipelineKind kind = detector::ParsePipelineKind(config.pipeline);
  if (!detector::UsesRange(kind)) return std::nullopt;
  const std::vector<std::string> types = SensorTypes(rig);
  std::vector<std::string> names;
  for (const core::SensorCalibration& c : rig.calibration().sensors) names.push_back(c.name);
  const std::string depth = loop::PickLoopSensors(config, names, types).depth;
  const std::string type = types[std::find(names.begin(), names.end(), depth) - names.begin()];
  return config.range.Load(detector::RangeSettings::ModelsFolder(
                               (fs::path(core::AssetsDir()) / "models").string(), type),
                           kind == detector::PipelineKind::kRange
                               ? detector::RangeFeatureSet::kShape
                               : detector::RangeFeatureSet::kShapeAndInfrared);
}

// The vehicle's true speed along its x (negative reversing) and yaw rate between two poses dt
// apart.
detector::VehicleMotion TrueMotion(const scenes::WorldPose& a, const scenes::WorldPose& b,
                                   double dt) {
  detector::VehicleMotion m;
  const core::Vec3 d = b.X_WV.translation() - a.X_WV.translation();
  m.speed_mps = d.dot(a.X_WV.linear().col(0)) / std::max(dt, 1e-9);
  m.yaw_rate_rps =
      std::remainder(sim::Yaw(b.X_WV) - sim::Yaw(a.X_WV), 2 * M_PI) / std::max(dt, 1e-9);
  return m;
}

// The count, mean, median and maximum of wall times (s).
nlohmann::json TimeStats(std::vector<double> times_s) {
  std::sort(times_s.begin(), times_s.end());
  double sum = 0;
  for (double s : times_s) sum += s;
  return {{"steps", times_s.size()},
          {"mean_s", times_s.empty() ? 0.0 : sum / times_s.size()},
          {"median_s", times_s.empty() ? 0.0 : times_s[times_s.size() / 2]},
          {"max_s", times_s.empty() ? 0.0 : times_s.back()}};
}

}  // namespace

LoopDriver::LoopDriver(const ScenarioSession& session, const loop::LoopConfig& config,
                       sim::Simulator* simulator)
    : session_(session),
      config_(config),
      simulator_(simulator),
      odometer_(config.odometry, session.scenario().seed) {
  // The response's controller before the first step, then the pose at t = 0: the odometry
  // frame's origin and the vehicle's outline.
  if (loop::ParseResponse(config.response) == loop::Response::kIntervention &&
      session.scenario().vehicle) {
    auto controller = std::make_unique<loop::InterventionController>(
        *session.scenario().vehicle, config.safety.actuate_latency_s);
    intervention_ = controller.get();
    simulator->SetController(std::move(controller));
  }
  simulator->AdvanceTo(0);
  const scenes::WorldPose start = simulator->track().PoseAt(0);
  vehicle_ = KnowledgeOf(session, start);
  safety_ = config.safety;
  safety_.driver_reaction_s = vehicle_.reaction_s;
  safety_.brake_decel_mps2 = vehicle_.brake_decel_mps2;
  loop_ = std::make_unique<loop::ClosedLoop>(
      config, session.believed_calibration(), SensorTypes(session.rig()), vehicle_,
      LoadLoopClassifier(config), LoadRangeModels(config, session.rig()));
  thermal_index_ = session.rig().Find(loop_->thermal_sensor());
  depth_index_ = session.rig().Find(loop_->depth_sensor());
  X_WO_ = start.X_WV;
  for (const core::PersonConfig& p : session.scenario().people) outcome_.people.push_back(p.name);
  for (const core::SensorCalibration& c : session.rig().calibration().sensors) {
    outcome_.sensors.push_back(c.name);
  }
}

loop::LoopInput LoopDriver::InputFor(double time_s) const {
  loop::LoopInput input;
  input.time_s = time_s;
  auto frame = [&](int index) -> const sensors::SensorFrame* {
    return index >= 0 && session_.IsSelected(index) ? session_.LastFrame(index) : nullptr;
  };
  if (const sensors::SensorFrame* f = frame(thermal_index_)) {
    input.thermal = std::get_if<core::ThermalFrame>(f);
  }
  if (const sensors::SensorFrame* f = frame(depth_index_)) {
    input.tof = std::get_if<core::ToFFrame>(f);
    input.structured_light = std::get_if<core::StructuredLightFrame>(f);
  }
  return input;
}

StepTruth LoopDriver::TruthAt(double time_s,
                              const std::vector<sensors::GroundTruthImages>& gt) const {
  StepTruth truth;
  truth.time_s = time_s;
  const scenes::World& world = session_.world();
  const sim::PoseTrack& track = simulator_->track();
  const scenes::WorldPose pose = track.PoseAt(time_s);
  constexpr double kHalfStep_s = 0.05;  // velocities by central differences
  const scenes::WorldPose before = track.PoseAt(std::max(0.0, time_s - kHalfStep_s));
  const scenes::WorldPose after = track.PoseAt(time_s + kHalfStep_s);
  const double dt = time_s + kHalfStep_s - std::max(0.0, time_s - kHalfStep_s);
  const core::Transform X_OW = X_WO_.inverse();
  const core::Transform X_VW = pose.X_WV.inverse();
  std::vector<detector::VehicleTrack> people_V;  // the true people as the assessment's tracks
  // Each sensor's ground-truth pixels per instance, counted once.
  std::vector<std::map<uint16_t, int>> pixels_per_instance(gt.size());
  for (std::size_t k = 0; k < gt.size(); ++k) {
    const core::ImageU16& instance = gt[k].instance;
    for (int y = 0; y < instance.height(); ++y) {
      for (int x = 0; x < instance.width(); ++x) ++pixels_per_instance[k][instance.at(x, y)];
    }
  }
  const core::Vec3 rig_W = session_.rig().X_WR(world, pose).translation();
  for (std::size_t a = 0; a < world.actors.size(); ++a) {
    const scenes::Actor& actor = world.actors[a];
    if (actor.kind != scenes::ActorKind::kPerson) continue;
    PersonTruth p;
    const core::Vec3 c_W = PersonBoxCentre(actor, pose.X_WP[a], pose.X_WA[a]);
    const core::Vec3 b_W = PersonBoxCentre(actor, before.X_WP[a], before.X_WA[a]);
    const core::Vec3 e_W = PersonBoxCentre(actor, after.X_WP[a], after.X_WA[a]);
    p.position_O = (X_OW * c_W).head<2>();
    p.velocity_O = (X_OW.linear() * (e_W - b_W) / std::max(dt, 1e-9)).head<2>();
    p.range_m = (c_W - rig_W).head<2>().norm();
    detector::VehicleTrack t;
    t.id = static_cast<int>(people_V.size());
    t.position_m = (X_VW * c_W).head<2>();
    t.velocity_mps = (X_VW.linear() * (e_W - b_W) / std::max(dt, 1e-9)).head<2>();
    t.confirmed = true;
    people_V.push_back(t);
    for (const std::map<uint16_t, int>& pixels : pixels_per_instance) {
      const auto it = pixels.find(actor.instance_id);
      p.visible.push_back(it != pixels.end() && it->second >= kVisiblePixels);
    }
    truth.people.push_back(p);
  }
  // Who is truly in the path or will enter it within the horizon (the same assessment on the
  // true people and the vehicle's true motion).
  const detector::CollisionAssessment a = detector::AssessCollisions(
      TrueMotion(before, after, dt), vehicle_.geometry, safety_, people_V);
  for (const detector::TrackAssessment& t : a.tracks) {
    truth.people[t.id].in_path_within_horizon = t.in_path || std::isfinite(t.ttc_s);
    truth.people[t.id].ttc_s = t.ttc_s;
  }
  return truth;
}

void LoopDriver::Step(double time_s, const std::string& frame_dir,
                      const std::vector<sensors::GroundTruthImages>& ground_truth) {
  loop::LoopInput input = InputFor(time_s);
  for (const sim::OdometrySample& s : odometer_.SamplesUntil(simulator_->track(), time_s)) {
    input.odometry.push_back({s.time_s, s.speed_mps, s.yaw_rate_rps});
  }
  loop::LoopStep step = loop_->Step(input);
  if (step.ran) processing_s_.push_back(step.processing_s);
  if (step.icp_s) icp_s_.push_back(*step.icp_s);
  RaiseAlert(step);
  io::WriteFileAtomic((fs::path(frame_dir) / "detections.json").string(),
                      loop::StepJson(step, loop_->pipeline()).dump(2) + "\n");
  outcome_.truth.push_back(TruthAt(step.ran ? step.detection_time_s : time_s, ground_truth));
  outcome_.steps.push_back(std::move(step));
}

void LoopDriver::RaiseAlert(const loop::LoopStep& step) {
  if (!step.ran) return;
  const detector::CollisionAssessment& a = step.assessment;
  if (a.level > kNoAlert) {
    // The driver hears every alert; an intervention also brakes automatically with that
    // response.
    const double t = std::max(step.alert_time_s, simulator_->time_s());
    simulator_->RaiseAlert(ToSimAlert(a.level), t);
    if (a.level == detector::AlertLevel::kIntervention && intervention_ != nullptr) {
      intervention_->Intervene(t);
    }
  }
  if (a.level > level_) {
    AlertEvent event;
    event.time_s = step.alert_time_s;
    event.detection_time_s = step.detection_time_s;
    event.level = a.level;
    event.track_id = a.track_id;
    for (const detector::TrackAssessment& t : a.tracks) {
      if (t.id == a.track_id) event.ttc_s = t.ttc_s, event.distance_m = t.distance_m;
    }
    outcome_.alerts.push_back(event);
  }
  level_ = a.level;
}

nlohmann::json LoopDriver::EgoMotionJson() const {
  // Each source's pose against the true vehicle pose (in the odometry frame) at the last step.
  if (outcome_.steps.empty()) return nullptr;
  const double t = outcome_.truth.back().time_s;
  const core::Transform X_OV = X_WO_.inverse() * simulator_->track().PoseAt(t).X_WV;
  const auto drift = [&](const char* source, const detector::Pose2& ego) {
    const double error_m =
        (X_OV.translation().head<2>() - Eigen::Vector2d(ego.x_m, ego.y_m)).norm();
    const double distance_m = X_OV.translation().head<2>().norm();
    return nlohmann::json{
        {"source", source},
        {"time_s", t},
        {"distance_m", distance_m},
        {"position_error_m", error_m},
        {"drift_per_10m_m",
         distance_m > 0.1 ? nlohmann::json(10 * error_m / distance_m) : nlohmann::json()}};
  };
  nlohmann::json out = drift("odometry", loop_->ego().PoseAt(t));
  out["loop_uses"] = config_.ego_motion;
  out["icp"] = nullptr;
  if (const detector::IcpOdometry* icp = loop_->icp()) {
    out["icp"] = drift("icp", icp->PoseAt(t, loop_->ego()));
    out["icp"]["matched_frames"] = icp->matched_frames();
    out["icp"]["failed_frames"] = icp->failed_frames();
  }
  return out;
}

nlohmann::json LoopDriver::EventsJson() const {
  nlohmann::json out;
  out["pipeline"] = detector::PipelineKindName(loop_->pipeline());
  out["response"] = config_.response;
  out["depth_sensor"] = loop_->depth_sensor();
  out["thermal_sensor"] = loop_->thermal_sensor();
  out["latency_s"] =
      config_.latency_s ? nlohmann::json(*config_.latency_s) : nlohmann::json("measured");
  out["people"] = PeopleOutcomeJson(outcome_);
  const nlohmann::json alerts = AlertsJson(outcome_);
  out["alerts"] = alerts["alerts"];
  out["false_alerts"] = alerts["false_alerts"];
  out["ego_motion"] = EgoMotionJson();
  return out;
}

nlohmann::json LoopDriver::TimingJson() const {
  nlohmann::json out = TimeStats(processing_s_);
  out["icp"] = loop_->icp() ? TimeStats(icp_s_) : nlohmann::json();
  return out;
}

}  // namespace tofir::eval
