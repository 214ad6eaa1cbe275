#include "detector/ego/dead_reckoning.h"

#include <algorithm>
#include <cmath>

#include "core/config_reader.h"
#include "core/error.h"

namespace tofir::detector {

core::Transform Pose2::X_OV() const {
  core::Transform X = core::Transform::Identity();
  X.linear() = Eigen::AngleAxisd(yaw_rad, core::Vec3::UnitZ()).toRotationMatrix();
  X.translation() = core::Vec3(x_m, y_m, 0);
  return X;
}

Pose2 Compose(const Pose2& a, const Pose2& b) {
  const double c = std::cos(a.yaw_rad), s = std::sin(a.yaw_rad);
  return {b.time_s, a.x_m + c * b.x_m - s * b.y_m, a.y_m + s * b.x_m + c * b.y_m,
          a.yaw_rad + b.yaw_rad};
}

Pose2 Between(const Pose2& from, const Pose2& to) {
  const double c = std::cos(from.yaw_rad), s = std::sin(from.yaw_rad);
  const double dx = to.x_m - from.x_m, dy = to.y_m - from.y_m;
  return {to.time_s, c * dx + s * dy, -s * dx + c * dy,
          std::remainder(to.yaw_rad - from.yaw_rad, 2 * core::kPi)};
}

namespace {

// The unicycle model over dt from `pose` with speed v and yaw rate w (midpoint heading).
Pose2 Integrate(const Pose2& pose, double v, double w, double dt) {
  Pose2 next;
  next.time_s = pose.time_s + dt;
  const double mid = pose.yaw_rad + 0.5 * w * dt;
  next.x_m = pose.x_m + v * dt * std::cos(mid);
  next.y_m = pose.y_m + v * dt * std::sin(mid);
  next.yaw_rad = pose.yaw_rad + w * dt;
  return next;
}

}  // namespace

void DeadReckoning::Add(const OdometryReading& reading) {
  if (readings_.empty()) {
    poses_.push_back({reading.time_s, 0, 0, 0});
  } else {
    if (!(reading.time_s > readings_.back().time_s)) {
      throw core::Error(
          "odometry readings must come in increasing time: " + core::FormatNumber(reading.time_s) +
          " s after " + core::FormatNumber(readings_.back().time_s) + " s");
    }
    // The previous reading holds over the interval that ends at this one.
    const OdometryReading& last = readings_.back();
    poses_.push_back(
        Integrate(poses_.back(), last.speed_mps, last.yaw_rate_rps, reading.time_s - last.time_s));
  }
  readings_.push_back(reading);
}

std::size_t IntervalIndex(const std::vector<Pose2>& poses, double time_s) {
  const auto after = std::upper_bound(poses.begin(), poses.end(), time_s,
                                      [](double t, const Pose2& p) { return t < p.time_s; });
  return static_cast<std::size_t>(after - poses.begin()) - 1;
}

Pose2 DeadReckoning::PoseAt(double time_s) const {
  if (poses_.empty()) return {time_s, 0, 0, 0};
  if (time_s <= poses_.front().time_s) return poses_.front();
  if (time_s >= poses_.back().time_s) {
    const OdometryReading& last = readings_.back();
    return Integrate(poses_.back(), last.speed_mps, last.yaw_rate_rps,
                     time_s - poses_.back().time_s);
  }
  // The interval holding time_s, integrated from its start with its reading.
  const std::size_t i = IntervalIndex(poses_, time_s);
  return Integrate(poses_[i], readings_[i].speed_mps, readings_[i].yaw_rate_rps,
                   time_s - poses_[i].time_s);
}

}  // namespace tofir::detector
