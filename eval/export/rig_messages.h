// Where the rig is, as ROS 2 messages (docs/ros.md): the cameras in the rig ("/tf_static",
// rig -> <sensor>_optical_frame), the rig in the world ("/tf", world -> rig, from a frame's
// labels.json) and nav_msgs/Odometry of the rig along a run.
#pragma once

#include <string>
#include <vector>

#include "core/calibration.h"
#include "core/math.h"
#include "io/ros2/messages.h"

namespace tofir::eval {

inline constexpr const char* kWorldFrame = "world";
inline constexpr const char* kRigFrame = "rig";

io::ros2::TransformStamped TransformOf(const core::Transform& X_parent_child,
                                       const std::string& parent, const std::string& child);

// rig -> <sensor>_optical_frame for every sensor (X_RS of the calibration).
io::ros2::TFMessage RigTransforms(const core::RigCalibration& calibration);

// labels.json "rig_in_world" (t_m, rpy_deg) of a frame folder; core::Error naming the file.
core::Transform RigInWorld(const std::string& frame_dir);

// The rig's pose at `at` and its twist, in the rig frame (REP 105: the twist is in
// child_frame_id), by central differences of the neighbouring poses (one-sided at the ends).
// Covariances are zero: the poses are the simulation's truth. Needs at least two poses at
// increasing times.
io::ros2::Odometry RigOdometry(const std::vector<core::Transform>& X_WR,
                               const std::vector<double>& times_s, std::size_t at);

}  // namespace tofir::eval
