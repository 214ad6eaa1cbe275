#include "detector/ego/icp_odometry.h"

#include <algorithm>

#include "core/config_reader.h"
#include "core/error.h"

namespace tofir::detector {

IcpOdometry::IcpOdometry(const IcpConfig& config, const core::Transform& X_VR)
    : config_(config), X_VR_(X_VR) {}

void IcpOdometry::Add(const DepthCloud& cloud, const std::vector<Detection>& people,
                      const DeadReckoning& odometry) {
  if (!poses_.empty() && !(cloud.time_s > poses_.back().time_s)) {
    throw core::Error(
        "depth clouds must come in increasing time: " + core::FormatNumber(cloud.time_s) +
        " s after " + core::FormatNumber(poses_.back().time_s) + " s");
  }
  BackgroundScan scan = PrepareScan(cloud, people, X_VR_, config_);
  if (poses_.empty()) {
    poses_.push_back(odometry.PoseAt(cloud.time_s));
  } else {
    const Pose2 odometry_motion =
        Between(odometry.PoseAt(poses_.back().time_s), odometry.PoseAt(cloud.time_s));
    last_match_ = MatchScans(previous_, scan, odometry_motion, config_);
    if (!last_match_.accepted) ++failed_;
    poses_.push_back(
        Compose(poses_.back(), last_match_.accepted ? last_match_.motion : odometry_motion));
  }
  previous_ = std::move(scan);
}

Pose2 IcpOdometry::PoseAt(double time_s, const DeadReckoning& odometry) const {
  if (poses_.empty() || time_s <= poses_.front().time_s) return odometry.PoseAt(time_s);
  if (time_s >= poses_.back().time_s) {
    const Pose2& last = poses_.back();
    return Compose(last, Between(odometry.PoseAt(last.time_s), odometry.PoseAt(time_s)));
  }
  // Linear between the two clouds around time_s.
  const std::size_t i = IntervalIndex(poses_, time_s);
  const Pose2& a = poses_[i];
  const Pose2& b = poses_[i + 1];
  const double w = (time_s - a.time_s) / (b.time_s - a.time_s);
  return {time_s, a.x_m + w * (b.x_m - a.x_m), a.y_m + w * (b.y_m - a.y_m),
          a.yaw_rad + w * (b.yaw_rad - a.yaw_rad)};
}

}  // namespace tofir::detector
