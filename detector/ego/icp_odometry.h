// Ego-motion by scan matching (docs/closed_loop.md "Ego-motion", `detector.ego_motion: icp`):
// the vehicle's pose in the odometry frame O chained from the planar motion ICP finds between
// successive depth clouds (detector/ego/scan_matching.h), each match started from the
// odometry's increment over the same interval. A frame whose match is refused takes the
// odometry's increment instead and is counted. The chain starts at the first cloud with the
// dead-reckoned pose there (O is the odometry's frame). Poses between clouds are interpolated;
// after the last cloud the odometry's motion since then is added to it.
#pragma once

#include <vector>

#include "core/math.h"
#include "detector/detection.h"
#include "detector/ego/dead_reckoning.h"
#include "detector/ego/scan_matching.h"
#include "detector/fusion/depth_cloud.h"

namespace tofir::detector {

class IcpOdometry {
 public:
  // `X_VR`: the rig on the vehicle (the clouds are in the rig frame).
  IcpOdometry(const IcpConfig& config, const core::Transform& X_VR);

  // Matches the cloud against the previous one, without the points near `people` (the person
  // detections of the cloud's frame). `odometry` must already cover the cloud's time (it gives
  // the initial increment). Clouds must come in increasing time (core::Error).
  void Add(const DepthCloud& cloud, const std::vector<Detection>& people,
           const DeadReckoning& odometry);
  // The pose at time_s; the odometry's pose before the first cloud.
  Pose2 PoseAt(double time_s, const DeadReckoning& odometry) const;

  // Clouds after the first.
  int matched_frames() const { return poses_.empty() ? 0 : static_cast<int>(poses_.size()) - 1; }
  int failed_frames() const { return failed_; }  // of those, the refused matches
  const ScanMatch& last_match() const { return last_match_; }

 private:
  IcpConfig config_;
  core::Transform X_VR_;
  BackgroundScan previous_;
  std::vector<Pose2> poses_;  // the pose at each cloud's time
  int failed_ = 0;
  ScanMatch last_match_;
};

}  // namespace tofir::detector
