#include "eval/dataset/frame_conditions.h"

#include <algorithm>

#include "sensor_models/tof/tof_point_cloud.h"

namespace tofir::eval {
namespace {

using nlohmann::json;

// Each medium: type, visibility, and for a local cloud its centre (world frame) and 1-sigma
// radius (both null for a homogeneous medium).
json MediaJson(const std::vector<core::MediumConfig>& media) {
  json list = json::array();
  for (const core::MediumConfig& m : media) {
    json entry = {{"type", m.type}, {"visibility_m", m.visibility_m}};
    if (m.center_m) {
      entry["center_m"] = {m.center_m->x(), m.center_m->y(), m.center_m->z()};
      entry["radius_m"] = m.radius_m;
    } else {
      entry["center_m"] = nullptr;
      entry["radius_m"] = nullptr;
    }
    list.push_back(entry);
  }
  return list;
}

// Exposure start and its windows in absolute time (as timeline.json); for a ToF camera also its
// points and how many are phase-wrapped in truth.
json SensorJson(const SensorExposure& s) {
  json windows = json::array();
  for (const sensors::ExposureWindow& w : s.windows) {
    windows.push_back({s.start_s + w.begin_s, s.start_s + w.end_s});
  }
  json entry = {{"exposure_start_s", s.start_s}, {"exposure_windows_s", windows}};
  if (s.tof != nullptr && s.true_distance_m != nullptr) {
    const sensors::PhaseWrapping w = sensors::CountPhaseWrapping(*s.tof, *s.true_distance_m);
    entry["unambiguous_range_m"] = s.tof->unambiguous_range_m;
    entry["points"] = w.points;
    entry["wrapped_points"] = w.wrapped;
    entry["wrapped_share"] = w.points > 0 ? static_cast<double>(w.wrapped) / w.points : 0.0;
  }
  return entry;
}

}  // namespace

json VehicleSpeedAt(const scenes::World& world, const scenes::PoseSource& poses, double time_s) {
  if (world.vehicle_actor < 0) return nullptr;
  // Backwards from the frame time: `tofir run` renders a frame once the simulation has reached
  // its exposures' end, which may be the frame time itself.
  constexpr double kInterval_s = 0.02;
  const double t0 = std::max(0.0, time_s - kInterval_s);
  const double t1 = t0 + kInterval_s;
  const core::Vec3 p0 = poses.PoseAt(t0).X_WV.translation();
  const core::Vec3 p1 = poses.PoseAt(t1).X_WV.translation();
  return (p1 - p0).norm() / kInterval_s;
}

json FrameConditions(const core::Scenario& scenario, const scenes::World& world,
                     const scenes::PoseSource& poses, double time_s,
                     const std::vector<SensorExposure>& sensors) {
  json per_sensor = json::object();
  for (const SensorExposure& s : sensors) per_sensor[s.name] = SensorJson(s);
  return {{"world_seed", scenario.seed},
          {"media", MediaJson(scenario.media)},
          {"air_temperature_c", core::KelvinToCelsius(world.air_temperature_K)},
          {"rock_temperature_c", core::KelvinToCelsius(world.rock_temperature_K)},
          {"vehicle_speed_mps", VehicleSpeedAt(world, poses, time_s)},
          {"sensors", per_sensor}};
}

}  // namespace tofir::eval
