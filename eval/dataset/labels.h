// labels.json of one frame (docs/dataset.md): per person the 2D box and visible fraction in each
// sensor, the 3D box and joints in rig and world frames, range, pose, clothing and whether the
// person is inside the vehicle's danger zone. Computed from ground truth only.
#pragma once

#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "core/calibration.h"
#include "core/image.h"
#include "core/scenario.h"
#include "scenes/world/world.h"

namespace tofir::eval {

// The ground-truth instance image of each sensor, by sensor name.
using InstanceImages = std::map<std::string, const core::ImageU16*>;

struct FrameContext {
  const core::Scenario* scenario = nullptr;
  const scenes::World* world = nullptr;
  const scenes::WorldPose* pose = nullptr;
  const core::RigCalibration* rig = nullptr;
  core::Transform X_WR = core::Transform::Identity();  // rig in world at the frame time
  int frame_index = 0;
  nlohmann::json conditions;  // FrameConditions (frame_conditions.h); null: none
};

// Version of labels.json's layout (its "version" key; "format" is "tofir-labels").
constexpr int kLabelsVersion = 1;

// The vehicle's outline at a pose, in the vehicle frame: its posed parts' box (world has a
// vehicle).
scenes::Bounds VehicleOutline(const scenes::World& world, const scenes::WorldPose& pose);

// The danger zone (vehicle frame): ahead of the vehicle's front (behind its rear when
// vehicle.direction is reverse) over its stopping distance v * reaction + v^2 / (2 a) plus a
// 1 m margin, and 0.5 m wider than the vehicle on each side;
// a = min(brake_decel_mps2, friction g). v is the configured speed_mps, or `speed_mps` when it
// is given (>= 0: the simulated speed of `tofir run`).
struct DangerZone {
  double x_begin_m = 0, x_end_m = 0, half_width_m = 0;
  bool Contains(const core::Vec3& p_V) const;
};
DangerZone ComputeDangerZone(const core::Scenario& scenario, const scenes::World& world,
                             const scenes::WorldPose& pose, double speed_mps = -1);

// The centre of a person's box3d (docs/dataset.md) in the world: the box of the posed parts in
// the body frame X_WB.
core::Vec3 PersonBoxCentre(const scenes::Actor& actor, const std::vector<core::Transform>& X_WP,
                           const core::Transform& X_WB);

nlohmann::json MakeLabels(const FrameContext& frame, const InstanceImages& instances);

// Every instance id of the world in increasing order, static objects and actors: its name, kind
// (static, person, vehicle, prop) and semantic class (the class of most of its triangles, as in
// gt/<sensor>_class.png).
nlohmann::json InstanceTable(const scenes::World& world);

// Pixels an actor would cover in a camera if nothing occluded it and the image were unbounded:
// its posed triangles projected and filled on the image plane extended by one image width and
// height on every side (the visible fraction's denominator, so that a person cut by the image
// border counts the part outside; triangles with a vertex closer than 5 cm or behind the camera
// are left out).
int UnoccludedPixelCount(const scenes::Actor& actor, const std::vector<core::Transform>& X_WP,
                         const core::SensorCalibration& sensor, const core::Transform& X_WS);

}  // namespace tofir::eval
