#include "eval/dataset/labels.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace tofir::eval {

using core::Transform;
using core::Vec3;
using nlohmann::json;

namespace {

json ToJson(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

// Posed bounds of an actor in frame F (X_FW maps world into F).
scenes::Bounds PosedBounds(const scenes::Actor& actor, const std::vector<Transform>& X_WP,
                           const Transform& X_FW) {
  scenes::Bounds b;
  for (std::size_t p = 0; p < actor.parts.size(); ++p) {
    const Transform X_FP = X_FW * X_WP[p];
    for (const core::Vec3f& v : actor.parts[p].mesh.vertices) b.Extend(X_FP * v.cast<double>());
  }
  return b;
}

json Box3d(const scenes::Bounds& body_bounds, const Transform& X_FB) {
  const Vec3 centre_B = 0.5 * (body_bounds.lo + body_bounds.hi);
  const Vec3 forward_F = X_FB.linear().col(0);
  return json{{"center_m", ToJson(X_FB * centre_B)},
              {"size_m", ToJson(body_bounds.hi - body_bounds.lo)},
              {"yaw_deg", core::RadToDeg(std::atan2(forward_F.y(), forward_F.x()))}};
}

}  // namespace

bool DangerZone::Contains(const Vec3& p_V) const {
  return p_V.x() >= x_begin_m && p_V.x() <= x_end_m && std::abs(p_V.y()) <= half_width_m;
}

scenes::Bounds VehicleOutline(const scenes::World& world, const scenes::WorldPose& pose) {
  TOFIR_CHECK(world.vehicle_actor >= 0);
  return PosedBounds(world.actors[world.vehicle_actor], pose.X_WP[world.vehicle_actor],
                     pose.X_WV.inverse());
}

DangerZone ComputeDangerZone(const core::Scenario& scenario, const scenes::World& world,
                             const scenes::WorldPose& pose, double speed_mps) {
  DangerZone zone;
  if (world.vehicle_actor < 0 || !scenario.vehicle) return zone;
  const scenes::Bounds b = VehicleOutline(world, pose);
  const core::VehicleConfig& v = *scenario.vehicle;
  const double speed = speed_mps >= 0 ? speed_mps : v.speed_mps;
  const double decel = std::min(v.brake_decel_mps2, v.friction * core::kGravity_mps2);
  const double reach_m = speed * v.reaction_s + speed * speed / (2.0 * decel) + 1.0;
  // In the direction of travel: ahead of the front, or behind the rear when reversing.
  if (v.travel_sign() > 0) {
    zone.x_begin_m = b.hi.x();
    zone.x_end_m = b.hi.x() + reach_m;
  } else {
    zone.x_begin_m = b.lo.x() - reach_m;
    zone.x_end_m = b.lo.x();
  }
  zone.half_width_m = 0.5 * (b.hi.y() - b.lo.y()) + 0.5;
  return zone;
}

Vec3 PersonBoxCentre(const scenes::Actor& actor, const std::vector<Transform>& X_WP,
                     const Transform& X_WB) {
  const scenes::Bounds b = PosedBounds(actor, X_WP, X_WB.inverse());
  return X_WB * (0.5 * (b.lo + b.hi));
}

int UnoccludedPixelCount(const scenes::Actor& actor, const std::vector<Transform>& X_WP,
                         const core::SensorCalibration& sensor, const Transform& X_WS) {
  const core::CameraIntrinsics& k = sensor.intrinsics;
  // The image plane from (-W, -H) to (2W, 2H): pixel (u, v) of the image is (u + W, v + H).
  cv::Mat mask = cv::Mat::zeros(3 * k.height, 3 * k.width, CV_8UC1);
  const Transform X_SW = X_WS.inverse();
  constexpr int kShift = 4;  // sub-pixel vertex positions for cv::fillConvexPoly
  constexpr double kNear_m = 0.05;
  for (std::size_t p = 0; p < actor.parts.size(); ++p) {
    const scenes::TriangleMesh& mesh = actor.parts[p].mesh;
    const Transform X_SP = X_SW * X_WP[p];
    std::vector<Vec3> p_S(mesh.vertices.size());
    for (std::size_t i = 0; i < p_S.size(); ++i) p_S[i] = X_SP * mesh.vertices[i].cast<double>();
    for (const auto& tri : mesh.triangles) {
      cv::Point corners[3];
      bool in_front = true;
      for (int c = 0; c < 3; ++c) {
        core::Vec2 px;
        if (p_S[tri[c]].z() < kNear_m || !k.Project(p_S[tri[c]], &px)) {
          in_front = false;
          break;
        }
        // Pixel (u, v) covers [u - 0.5, u + 0.5): shift so that fill matches pixel centres.
        const core::Vec2 q = (px + core::Vec2(k.width + 0.5, k.height + 0.5)) * (1 << kShift);
        // Far outside the canvas: clamped (cv::fillConvexPoly clips what is outside it).
        constexpr double kLimit = 1 << 26;
        corners[c] = cv::Point(static_cast<int>(std::lround(std::clamp(q.x(), -kLimit, kLimit))),
                               static_cast<int>(std::lround(std::clamp(q.y(), -kLimit, kLimit))));
      }
      if (in_front) cv::fillConvexPoly(mask, corners, 3, cv::Scalar(255), cv::LINE_8, kShift);
    }
  }
  return cv::countNonZero(mask);
}

namespace {

const char* ActorKindName(scenes::ActorKind kind) {
  switch (kind) {
    case scenes::ActorKind::kPerson:
      return "person";
    case scenes::ActorKind::kVehicle:
      return "vehicle";
    case scenes::ActorKind::kProp:
      return "prop";
  }
  return "prop";
}

// What one instance id covers: name, kind and triangles per semantic class.
struct InstanceEntry {
  std::string name, kind;
  std::map<scenes::SemanticClass, std::size_t> triangles;
};

json InstanceJson(uint16_t id, const InstanceEntry& e) {
  const auto most =
      std::max_element(e.triangles.begin(), e.triangles.end(),
                       [](const auto& a, const auto& b) { return a.second < b.second; });
  const scenes::SemanticClass c =
      most == e.triangles.end() ? scenes::SemanticClass::kOther : most->first;
  return {{"instance_id", id},
          {"name", e.name},
          {"kind", e.kind},
          {"class", scenes::SemanticClassName(c)},
          {"class_id", static_cast<int>(c)}};
}

}  // namespace

json InstanceTable(const scenes::World& world) {
  std::map<uint16_t, InstanceEntry> entries;
  for (const scenes::StaticObject& o : world.statics) {
    InstanceEntry& e = entries[o.instance_id];
    if (e.name.empty()) e = {o.name, "static", {}};  // the first object of a shared id names it
    e.triangles[world.materials[o.material].semantic_class] += o.mesh.triangles.size();
  }
  for (const scenes::Actor& a : world.actors) {
    InstanceEntry& e = entries[a.instance_id];
    e.name = a.name;
    e.kind = ActorKindName(a.kind);
    for (const scenes::ActorPart& p : a.parts) {
      e.triangles[world.materials[p.material].semantic_class] += p.mesh.triangles.size();
    }
  }
  json table = json::array();
  for (const auto& [id, e] : entries) table.push_back(InstanceJson(id, e));
  return table;
}

namespace {

// Where the frame's rig and vehicle are, for the labels of every person.
struct RigAndVehicle {
  Transform X_RW;   // world in the rig
  Transform X_VW;   // world in the vehicle
  DangerZone zone;  // in the vehicle frame
};

// Each joint (the origin of a part) in the world and the rig.
json JointsJson(const scenes::Actor& actor, const std::vector<Transform>& X_WP,
                const Transform& X_RW) {
  json joints = json::object();
  for (std::size_t p = 0; p < actor.parts.size(); ++p) {
    const Vec3 joint_W = X_WP[p].translation();
    joints[actor.parts[p].name] = {{"world_m", ToJson(joint_W)}, {"rig_m", ToJson(X_RW * joint_W)}};
  }
  return joints;
}

// A person in one sensor: the 2D box from its instance image, and the visible fraction against
// the unoccluded area.
json SensorLabel(const FrameContext& frame, const scenes::Actor& actor,
                 const std::vector<Transform>& X_WP, const core::SensorCalibration& sensor,
                 const core::ImageU16& instance) {
  int x0 = instance.width(), y0 = instance.height(), x1 = -1, y1 = -1, visible = 0;
  for (int y = 0; y < instance.height(); ++y) {
    for (int x = 0; x < instance.width(); ++x) {
      if (instance.at(x, y) != actor.instance_id) continue;
      ++visible;
      x0 = std::min(x0, x);
      y0 = std::min(y0, y);
      x1 = std::max(x1, x);
      y1 = std::max(y1, y);
    }
  }
  const int unoccluded = UnoccludedPixelCount(actor, X_WP, sensor, frame.X_WR * sensor.X_RS);
  json s;
  s["visible_pixels"] = visible;
  s["visible_fraction"] =
      visible == 0 ? 0.0 : std::min(1.0, static_cast<double>(visible) / std::max(1, unoccluded));
  if (visible > 0) {
    s["box_xywh_px"] = json::array({x0, y0, x1 - x0 + 1, y1 - y0 + 1});
  } else {
    s["box_xywh_px"] = nullptr;
  }
  return s;
}

// The labels of person actor `a`: who, the 3D box, range, danger zone, joints, and per sensor
// that has an instance image its 2D box.
json PersonLabel(const FrameContext& frame, const InstanceImages& instances, std::size_t a,
                 const RigAndVehicle& frames) {
  const scenes::World& world = *frame.world;
  const scenes::WorldPose& pose = *frame.pose;
  const scenes::Actor& actor = world.actors[a];
  const std::vector<Transform>& X_WP = pose.X_WP[a];
  const Transform& X_WB = pose.X_WA[a];
  const scenes::Bounds body_bounds = PosedBounds(actor, X_WP, X_WB.inverse());
  const Vec3 centre_W = X_WB * (0.5 * (body_bounds.lo + body_bounds.hi));

  json person;
  person["name"] = actor.name;
  person["instance_id"] = actor.instance_id;
  if (actor.person_index >= 0) {
    const core::PersonConfig& config = frame.scenario->people[actor.person_index];
    person["pose"] = config.pose;
    person["clothing"] = config.clothing;
    person["carrying"] = config.carrying;
    person["hard_hat"] = config.hard_hat;
    person["height_m"] = config.height_m;
  }
  person["box3d_world"] = Box3d(body_bounds, X_WB);
  person["box3d_rig"] = Box3d(body_bounds, frames.X_RW * X_WB);
  person["range_m"] = (frames.X_RW * centre_W).norm();
  person["in_danger_zone"] =
      world.vehicle_actor >= 0 && frames.zone.Contains(frames.X_VW * centre_W);
  person["joints"] = JointsJson(actor, X_WP, frames.X_RW);

  json sensors = json::object();
  for (const core::SensorCalibration& sensor : frame.rig->sensors) {
    const auto it = instances.find(sensor.name);
    if (it == instances.end() || it->second == nullptr) continue;
    sensors[sensor.name] = SensorLabel(frame, actor, X_WP, sensor, *it->second);
  }
  person["sensors"] = sensors;
  return person;
}

}  // namespace

json MakeLabels(const FrameContext& frame, const InstanceImages& instances) {
  const scenes::World& world = *frame.world;
  const scenes::WorldPose& pose = *frame.pose;
  const Transform X_RW = frame.X_WR.inverse();
  const DangerZone zone = ComputeDangerZone(*frame.scenario, world, pose);
  const Transform X_VW = pose.X_WV.inverse();
  const RigAndVehicle frames{X_RW, X_VW, zone};

  // Every person in the world.
  json people = json::array();
  for (std::size_t a = 0; a < world.actors.size(); ++a) {
    if (world.actors[a].kind != scenes::ActorKind::kPerson) continue;
    people.push_back(PersonLabel(frame, instances, a, frames));
  }

  // The frame, where the rig is, the people, what was drawn, every instance id.
  json labels;
  labels["format"] = "tofir-labels";
  labels["version"] = kLabelsVersion;
  labels["frame"] = frame.frame_index;
  labels["time_s"] = pose.time_s;
  labels["scenario"] = frame.scenario->name;
  labels["rig_in_world"] = {{"t_m", ToJson(frame.X_WR.translation())},
                            {"rpy_deg", ToJson(core::RpyDegFromRotation(frame.X_WR.linear()))}};
  labels["people"] = people;
  if (!frame.conditions.is_null()) labels["conditions"] = frame.conditions;
  labels["instances"] = InstanceTable(world);
  return labels;
}

}  // namespace tofir::eval
