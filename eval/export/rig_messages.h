// Where the rig is, as ROS 2 messages (docs/ros.md): the TF tree world -> base_link (the
// vehicle) -> rig -> <sensor>_optical_frame from a frame's calibration.yaml and labels.json
// ("/tf_static" for what is fixed: the cameras in the rig and the rig in its mount; "/tf" for
// the vehicle in the world), and nav_msgs/Odometry of the vehicle along a run.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/calibration.h"
#include "core/math.h"
#include "io/ros2/messages.h"

namespace tofir::eval {

inline constexpr const char* kWorldFrame = "world";
inline constexpr const char* kVehicleFrame = "base_link";
inline constexpr const char* kRigFrame = "rig";

io::ros2::TransformStamped TransformOf(const core::Transform& X_parent_child,
                                       const std::string& parent, const std::string& child);

// Where a frame's labels.json puts the rig and the vehicle (docs/dataset.md).
struct FramePoses {
  core::Transform X_WR = core::Transform::Identity();  // rig_in_world
  std::optional<core::Transform> X_WV;  // vehicle_in_world: the scenario has a vehicle
  std::optional<core::Transform> X_VR;  // rig_in_vehicle: rig_mount is "vehicle"
};

// FramePoses of a frame folder; core::Error naming the file and key when one is missing or
// malformed (rig_mount "vehicle" needs rig_in_vehicle and vehicle_in_world).
FramePoses ReadFramePoses(const std::string& frame_dir);

// What does not move during a frame: the rig in its mount (base_link -> rig on the vehicle,
// world -> rig fixed in the world) and rig -> <sensor>_optical_frame for every sensor (X_RS of
// the calibration).
io::ros2::TFMessage StaticTransforms(const FramePoses& poses,
                                     const core::RigCalibration& calibration);

// The body's pose at `at` and its twist, in the body frame `child` (REP 105: the twist is in
// child_frame_id), by central differences of the neighbouring poses (one-sided at the ends).
// Covariances are zero: the poses are the simulation's truth. Needs at least two poses at
// increasing times.
io::ros2::Odometry BodyOdometry(const std::vector<core::Transform>& X_WB,
                                const std::vector<double>& times_s, std::size_t at,
                                const std::string& child);

}  // namespace tofir::eval
