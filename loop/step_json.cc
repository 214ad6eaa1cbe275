#include "loop/step_json.h"

#include <cmath>

namespace tofir::loop {
namespace {

nlohmann::json Finite(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

nlohmann::json Matrix(const Eigen::MatrixXd& m) {
  nlohmann::json rows = nlohmann::json::array();
  for (int r = 0; r < m.rows(); ++r) {
    nlohmann::json row = nlohmann::json::array();
    for (int c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json DetectionJson(const detector::Detection& d, const detector::GroundDetection& g) {
  nlohmann::json boxes = nlohmann::json::array();
  for (const detector::ImageBox& b : d.boxes) {
    boxes.push_back({{"sensor", b.sensor}, {"box", {b.x, b.y, b.width, b.height}}});
  }
  return {{"position_rig_m", {d.position_R.x(), d.position_R.y(), d.position_R.z()}},
          {"covariance_rig_m2", Matrix(d.covariance_R)},
          {"position_odom_m", {g.position_m.x(), g.position_m.y()}},
          {"score", d.score},
          {"sources", d.sources},
          {"exposure_times_s", d.exposure_times_s},
          {"boxes", boxes}};
}

nlohmann::json TrackJson(const LoopTrack& t) {
  const detector::Track& k = t.track;
  return {{"id", k.id},
          {"confirmed", k.confirmed},
          {"hits", k.hits},
          {"misses", k.misses},
          {"position_odom_m", {k.state(0), k.state(1)}},
          {"velocity_odom_mps", {k.state(2), k.state(3)}},
          {"position_vehicle_m", {t.in_vehicle.position_m.x(), t.in_vehicle.position_m.y()}},
          {"velocity_vehicle_mps", {t.in_vehicle.velocity_mps.x(), t.in_vehicle.velocity_mps.y()}},
          {"covariance_odom", Matrix(k.covariance)}};
}

nlohmann::json AssessmentJson(const detector::CollisionAssessment& a) {
  nlohmann::json tracks = nlohmann::json::array();
  for (const detector::TrackAssessment& t : a.tracks) {
    tracks.push_back({{"id", t.id},
                      {"in_path", t.in_path},
                      {"ahead_m", Finite(t.ahead_m)},
                      {"time_to_enter_s", Finite(t.time_to_enter_s)},
                      {"ttc_s", Finite(t.ttc_s)},
                      {"distance_m", Finite(t.distance_m)},
                      {"level", detector::AlertLevelName(t.level)}});
  }
  return {{"level", detector::AlertLevelName(a.level)},
          {"track_id", a.track_id},
          {"intervention_distance_m", a.intervention_distance_m},
          {"warning_distance_m", a.warning_distance_m},
          {"tracks", tracks}};
}

}  // namespace

nlohmann::json StepJson(const LoopStep& step, detector::PipelineKind pipeline) {
  nlohmann::json out;
  out["version"] = kDetectionsFormatVersion;
  out["pipeline"] = detector::PipelineKindName(pipeline);
  out["time_s"] = step.time_s;
  out["ran"] = step.ran;
  if (!step.ran) return out;
  out["detection_time_s"] = step.detection_time_s;
  out["latency_s"] = step.latency_s;
  out["alert_time_s"] = step.alert_time_s;
  out["ego_odom"] = {{"x_m", step.ego.x_m}, {"y_m", step.ego.y_m}, {"yaw_rad", step.ego.yaw_rad}};
  nlohmann::json detections = nlohmann::json::array();
  for (std::size_t i = 0; i < step.detections.size(); ++i) {
    detections.push_back(DetectionJson(step.detections[i], step.detections_O[i]));
  }
  out["detections"] = detections;
  nlohmann::json tracks = nlohmann::json::array();
  for (const LoopTrack& t : step.tracks) tracks.push_back(TrackJson(t));
  out["tracks"] = tracks;
  out["assessment"] = AssessmentJson(step.assessment);
  return out;
}

}  // namespace tofir::loop
