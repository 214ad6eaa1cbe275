// Ego-motion from odometry (docs/closed_loop.md "Ego-motion"): the vehicle's pose in the
// odometry frame O (the vehicle frame at the first sample: x forward, y left) integrated from
// wheel speed and yaw rate samples by the midpoint rule on the unicycle model
//   ψ_{k+1} = ψ_k + ω_k Δt,   p_{k+1} = p_k + v_k Δt (cos, sin)(ψ_k + ω_k Δt / 2).
// A pose between samples is integrated from the sample before it (the loop asks for a
// detection's exposure time). Drift grows with distance: a speed scale error s gives s of the
// distance along the path; a gyro bias b gives a lateral error of about b d² / (2 v) after distance
// d.
#pragma once

#include <vector>

#include "core/math.h"

namespace tofir::detector {

// One odometry reading (the sim's Odometer produces them; the detector only sees these).
struct OdometryReading {
  double time_s = 0;
  double speed_mps = 0;
  double yaw_rate_rps = 0;
};

// A planar pose in the odometry frame.
struct Pose2 {
  double time_s = 0;
  double x_m = 0, y_m = 0, yaw_rad = 0;
  // The vehicle frame in O as a 3D transform (z = 0).
  core::Transform X_OV() const;
};

// Planar poses as rigid motions (the time is b's, `to`'s): a ∘ b, the pose b given in a's
// frame taken to the frame a is given in (the yaws add, unwrapped as the dead reckoning's); and
// the pose of `to` in `from`'s frame (its yaw in (−π, π]).
Pose2 Compose(const Pose2& a, const Pose2& b);
Pose2 Between(const Pose2& from, const Pose2& to);

// The index i of the poses (in time order) with poses[i].time_s <= time_s < poses[i + 1].time_s,
// for a time inside their span.
std::size_t IntervalIndex(const std::vector<Pose2>& poses, double time_s);

class DeadReckoning {
 public:
  // Readings must come in increasing time (core::Error otherwise).
  void Add(const OdometryReading& reading);
  // The pose at time_s: interpolated between integrated poses, held before the first and
  // extrapolated with the last reading after the last.
  Pose2 PoseAt(double time_s) const;
  // The latest reading (zero before any).
  OdometryReading latest() const {
    return readings_.empty() ? OdometryReading{} : readings_.back();
  }

 private:
  std::vector<OdometryReading> readings_;
  std::vector<Pose2> poses_;  // the pose at each reading's time
};

}  // namespace tofir::detector
