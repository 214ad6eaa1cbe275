#include "scenes/actors/scripted_motion.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace tofir::scenes {
namespace {

core::Transform BodyFrame(const core::Vec2& xy, double heading_rad) {
  core::Transform X = core::Transform::Identity();
  X.linear() = Eigen::AngleAxisd(heading_rad, core::Vec3::UnitZ()).toRotationMatrix();
  X.translation() = core::Vec3(xy.x(), xy.y(), 0);
  return X;
}

}  // namespace

ScriptedMotion::ScriptedMotion(const World& world, const core::Scenario& scenario) {
  for (const core::PersonConfig& p : scenario.people) {
    Walker w;
    w.spec = PersonSpecFromConfig(p);
    w.configured = ParsePersonPose(p.pose, p.where);
    w.speed_mps = p.speed_mps;
    w.start_time_s = p.start_time_s;
    w.heading_rad = core::DegToRad(p.heading_deg);
    for (const core::PoseEventConfig& e : p.events) {
      w.event_times_s.push_back(e.time_s);
      w.event_poses.push_back(ParsePersonPose(e.pose, e.where));
    }
    w.points.push_back(p.start_m.head<2>());
    w.cumulative.push_back(0);
    for (const core::Vec3& q : p.waypoints_m) {
      const double step = (q.head<2>() - w.points.back()).norm();
      if (step <= 1e-9) continue;  // repeated points add nothing
      w.points.push_back(q.head<2>());
      w.cumulative.push_back(w.cumulative.back() + step);
    }
    walkers_.push_back(std::move(w));
  }
  if (scenario.vehicle) {
    has_vehicle_ = true;
    vehicle_start_ = scenario.vehicle->start_m.head<2>();
    vehicle_heading_rad_ = core::DegToRad(scenario.vehicle->heading_deg);
    vehicle_velocity_mps_ = scenario.vehicle->travel_sign() * scenario.vehicle->speed_mps;
    vehicle_model_ = MakeVehicle(ParseVehicleType(scenario.vehicle->type, scenario.vehicle->where),
                                 world.materials);
  }
  // The world must be the one BuildWorld made from this scenario.
  for (std::size_t a = 0; a < world.actors.size(); ++a) {
    const Actor& actor = world.actors[a];
    ActorSlot slot;
    slot.parts = actor.parts.size();
    if (actor.kind == ActorKind::kPerson && actor.person_index >= 0) {
      TOFIR_CHECK(actor.person_index < static_cast<int>(walkers_.size()));
      slot.person = actor.person_index;
      TOFIR_CHECK(
          PersonPartTransforms(walkers_[slot.person].spec, PersonPose::kStanding, 0).size() ==
          slot.parts);
    }
    if (static_cast<int>(a) == world.vehicle_actor) {
      TOFIR_CHECK(has_vehicle_ && vehicle_model_.parts.size() == slot.parts);
      slot.vehicle = true;
    }
    actors_.push_back(slot);
  }
}

double ScriptedMotion::WalkingTime(const Walker& w, double time_s) {
  // Walking is allowed before the first event and after every `walking` event.
  double walked = 0, begin = w.start_time_s;
  bool allowed = true;
  for (std::size_t e = 0; e <= w.event_times_s.size(); ++e) {
    const double end = e < w.event_times_s.size() ? w.event_times_s[e] : time_s;
    const double hi = std::min(end, time_s);
    if (allowed && hi > begin) walked += hi - begin;
    if (e == w.event_times_s.size() || end >= time_s) break;
    begin = std::max(begin, end);
    allowed = w.event_poses[e] == PersonPose::kWalking;
  }
  return walked;
}

ScriptedMotion::PersonState ScriptedMotion::PersonAt(int person, double time_s) const {
  const Walker& w = walkers_.at(person);
  PersonState state;
  const double total = w.cumulative.back();
  const double s = std::min(total, w.speed_mps * WalkingTime(w, time_s));
  state.distance_m = s;
  // The pose of the last event so far, else the configured one.
  PersonPose current = w.configured;
  for (std::size_t e = 0; e < w.event_times_s.size() && w.event_times_s[e] <= time_s; ++e) {
    current = w.event_poses[e];
  }
  const bool walking_allowed = w.event_times_s.empty() || time_s < w.event_times_s.front() ||
                               current == PersonPose::kWalking;
  state.moving =
      total > 0 && w.speed_mps > 0 && time_s >= w.start_time_s && s < total && walking_allowed;
  // Position along the polyline and the direction of the current segment.
  core::Vec2 xy = w.points.back();
  core::Vec2 direction = core::Vec2::Zero();
  for (std::size_t k = 1; k < w.points.size(); ++k) {
    if (s <= w.cumulative[k] || k + 1 == w.points.size()) {
      const double length = w.cumulative[k] - w.cumulative[k - 1];
      const double f = std::clamp((s - w.cumulative[k - 1]) / length, 0.0, 1.0);
      xy = w.points[k - 1] + f * (w.points[k] - w.points[k - 1]);
      direction = (w.points[k] - w.points[k - 1]) / length;
      break;
    }
  }
  if (w.points.size() == 1) xy = w.points.front();
  // Stopped on the way by an event, a person keeps facing along the path.
  const bool on_the_way = s > 0 && s < total;
  const double heading = state.moving || (on_the_way && !walking_allowed)
                             ? std::atan2(direction.y(), direction.x())
                             : w.heading_rad;
  state.X_WB = BodyFrame(xy, heading);
  state.pose = state.moving ? PersonPose::kWalking : current;
  const double cycles = s / StrideLength(w.spec);
  state.gait_phase = cycles - std::floor(cycles);
  return state;
}

core::Transform ScriptedMotion::VehicleAt(double time_s) const {
  if (!has_vehicle_) return core::Transform::Identity();
  const double d = vehicle_velocity_mps_ * time_s;
  const core::Vec2 dir(std::cos(vehicle_heading_rad_), std::sin(vehicle_heading_rad_));
  return BodyFrame(vehicle_start_ + d * dir, vehicle_heading_rad_);
}

WorldPose ScriptedMotion::PoseAt(double time_s) const {
  WorldPose pose;
  pose.time_s = time_s;
  pose.X_WP.resize(actors_.size());
  pose.X_WA.resize(actors_.size(), core::Transform::Identity());
  pose.X_WV = VehicleAt(time_s);
  for (std::size_t a = 0; a < actors_.size(); ++a) {
    const ActorSlot& slot = actors_[a];
    std::vector<core::Transform> X_BP;
    core::Transform X_WB = core::Transform::Identity();
    if (slot.person >= 0) {
      const PersonState s = PersonAt(slot.person, time_s);
      X_WB = s.X_WB;
      X_BP = PersonPartTransforms(walkers_[slot.person].spec, s.pose, s.gait_phase);
    } else if (slot.vehicle) {
      X_WB = pose.X_WV;
      X_BP = VehiclePartTransforms(vehicle_model_, vehicle_velocity_mps_ * time_s);
    } else {
      X_BP.assign(slot.parts, core::Transform::Identity());  // props stay where they are
    }
    pose.X_WA[a] = X_WB;
    pose.X_WP[a].reserve(X_BP.size());
    for (const core::Transform& X : X_BP) pose.X_WP[a].push_back(X_WB * X);
  }
  return pose;
}

}  // namespace tofir::scenes
