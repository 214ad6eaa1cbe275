#include "detector/safety/swept_path.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/math.h"

namespace tofir::detector {

TravelFrame TravelFrameOf(const VehicleMotion& motion, const VehicleGeometry& geometry) {
  TravelFrame f{motion, geometry, 1.0};
  if (motion.speed_mps >= -kReversingSpeed_mps) {
    f.motion.speed_mps = std::max(motion.speed_mps, 0.0);
    return f;
  }
  f.sign = -1;
  f.motion.speed_mps = -motion.speed_mps;
  f.geometry.front_m = geometry.rear_m;
  f.geometry.rear_m = geometry.front_m;
  return f;
}

SweptPath::SweptPath(const VehicleMotion& motion, const VehicleGeometry& geometry,
                     double lateral_margin_m, double length_m)
    : half_width_m_(0.5 * geometry.width_m + lateral_margin_m),
      front_m_(geometry.front_m),
      length_m_(length_m) {
  TOFIR_CHECK(std::isfinite(motion.speed_mps) && std::isfinite(motion.yaw_rate_rps));
  TOFIR_CHECK(geometry.width_m > 0 && geometry.front_m >= 0 && geometry.rear_m >= 0 &&
              lateral_margin_m >= 0);
  TOFIR_CHECK(length_m >= 0 && std::isfinite(length_m));
  // A standing vehicle does not advance along an arc: its path is the band ahead.
  const double speed_mps = std::max(motion.speed_mps, 0.0);
  const double curvature_per_m = speed_mps > 0 ? motion.yaw_rate_rps / speed_mps : 0.0;
  straight_ = std::abs(curvature_per_m) * length_m * length_m / 2 < kStraightOffset_m;
  left_m_ = right_m_ = half_width_m_;
  if (straight_) {
    radius_m_ = abs_radius_m_ = std::numeric_limits<double>::infinity();
    return;
  }
  radius_m_ = 1.0 / curvature_per_m;
  abs_radius_m_ = std::abs(radius_m_);
  // The outer front corner of the widened outline sweeps the widest circle about c.
  const double outer_m = std::hypot(abs_radius_m_ + half_width_m_, front_m_) - abs_radius_m_;
  (radius_m_ > 0 ? right_m_ : left_m_) = outer_m;
}

double SweptPath::Angle(const Eigen::Vector2d& p) const {
  const double side = radius_m_ > 0 ? 1.0 : -1.0;
  return std::atan2(p.x(), side * (radius_m_ - p.y()));
}

double SweptPath::Radius(const Eigen::Vector2d& p) const {
  return std::hypot(p.x(), p.y() - radius_m_);
}

double SweptPath::FrontAngle(double rho_m) const {
  // The inner side of the widened outline runs at distance inner_m from c (negative when c lies
  // inside the outline); its bumper corner is at radius hypot(inner_m, front).
  const double inner_m = abs_radius_m_ - half_width_m_;
  if (rho_m >= std::hypot(inner_m, front_m_)) return std::asin(front_m_ / rho_m);
  // Radii the bumper does not reach meet the inner side first; circles inside the outline never.
  if (rho_m < std::abs(inner_m)) return core::kPi;
  return std::atan2(std::sqrt(rho_m * rho_m - inner_m * inner_m), inner_m);
}

PathCoordinates SweptPath::Locate(const Eigen::Vector2d& p) const {
  if (straight_) return {p.x(), p.y(), p.x() - front_m_};
  const double side = radius_m_ > 0 ? 1.0 : -1.0;
  const double phi = Angle(p);
  const double rho_m = Radius(p);
  return {abs_radius_m_ * phi, side * (abs_radius_m_ - rho_m),
          abs_radius_m_ * (phi - FrontAngle(rho_m))};
}

bool SweptPath::InBand(const PathCoordinates& c, double extra_m) const {
  return c.lateral_m >= -(right_m_ + extra_m) && c.lateral_m <= left_m_ + extra_m;
}

bool SweptPath::Contains(const Eigen::Vector2d& p) const {
  const PathCoordinates c = Locate(p);
  return InBand(c, 0.0) && c.ahead_m >= 0 && c.ahead_m <= length_m_;
}

Eigen::Matrix2d SweptPath::Jacobian(const Eigen::Vector2d& p) const {
  if (straight_) return Eigen::Matrix2d::Identity();
  // s = |R| phi with dphi/dp = sign(R) (-r_y, r_x) / rho^2 and lateral = sign(R) (|R| - rho),
  // r = p - c.
  const double side = radius_m_ > 0 ? 1.0 : -1.0;
  const Eigen::Vector2d r(p.x(), p.y() - radius_m_);
  const double rho2 = r.squaredNorm();
  Eigen::Matrix2d jacobian;
  jacobian.row(0) = abs_radius_m_ * side * Eigen::Vector2d(-r.y(), r.x()).transpose() / rho2;
  jacobian.row(1) = -side * r.transpose() / std::sqrt(rho2);
  return jacobian;
}

}  // namespace tofir::detector
