// The swept path of a vehicle ahead of its front bumper (docs/closed_loop.md, "Collision
// assessment"): the ground its outline, widened by a lateral margin on each side, covers while it
// keeps its current speed v and yaw rate omega (ISO 21815-3's "intended path" of the machine).
//
// Frame: the vehicle frame at the path's start, x forward, y left, origin at the rear-axle centre
// on the floor, metres; the path is fixed to the ground from then on. The rear axle follows a
// straight line (|curvature| tiny, or v = 0) or an arc of signed radius R = v / omega (R > 0
// turns left) about the turn centre c = (0, R). Path coordinates of a ground point p:
//   s        arc length of the rear axle's centreline at p's angle about c (straight: s = x);
//   lateral  signed offset from the centreline, + left (straight: y; arc: sign(R) (|R| - |p - c|));
//   ahead    how far the rear axle travels until the front of the widened outline reaches p
//            (straight: x - front; arc: |R| (phi - phi_front(rho)), the angle about c that the
//            leading edge at p's radius rho still has to turn; negative beside or behind it).
// On an arc the outline is a rectangle turning rigidly about c, so the outer front corner sweeps
// wider than the side (outer edge at radius sqrt((|R| + w)^2 + front^2), w the widened half
// width) and the inner side is the leading edge at radii the bumper does not reach. Points
// reached only after more than half a turn about c are outside the path.
//
// A reversing vehicle is the same problem in its travel frame (TravelFrame): the vehicle frame
// turned half a turn about the rear axle (x and y negate, the yaw rate keeps its sign), where it
// drives forward at -v and its rear bumper leads, at rear_m from the axle.
#pragma once

#include <Eigen/Core>

namespace tofir::detector {

// The vehicle's motion from odometry.
struct VehicleMotion {
  double speed_mps = 0;     // along the vehicle's x of the rear-axle centre: negative reversing
  double yaw_rate_rps = 0;  // + turning left
};

struct VehicleGeometry {
  double width_m = 0;  // > 0
  double front_m = 0;  // >= 0: from the rear axle to the front bumper
  double rear_m = 0;   // >= 0: from the rear axle back to the rear bumper
};

// The motion and geometry in the travel frame, and the rotation from the vehicle frame into it
// (+1: the vehicle frame itself, driving forward or standing; -1: reversing, half a turn).
struct TravelFrame {
  VehicleMotion motion;      // speed_mps >= 0
  VehicleGeometry geometry;  // front_m: the leading bumper's distance from the rear axle
  double sign = 1;
  Eigen::Vector2d FromVehicle(const Eigen::Vector2d& p_V) const { return sign * p_V; }
};
// Reversing below this speed counts as standing (assessed at the front): odometry noise around
// standstill must not flip the assessed end from one sample to the next.
constexpr double kReversingSpeed_mps = 0.05;
TravelFrame TravelFrameOf(const VehicleMotion& motion, const VehicleGeometry& geometry);

// Where a ground point lies relative to the path (see the header comment).
struct PathCoordinates {
  double s_m = 0;
  double lateral_m = 0;
  double ahead_m = 0;
};

class SweptPath {
 public:
  // The path is straight when the arc would leave its tangent by less than kStraightOffset_m
  // over length_m (curvature * length^2 / 2 below it).
  static constexpr double kStraightOffset_m = 0.01;

  // length_m >= 0: the rear axle's travel the path covers. A negative speed (reversing: use
  // TravelFrameOf first) counts as standing.
  SweptPath(const VehicleMotion& motion, const VehicleGeometry& geometry, double lateral_margin_m,
            double length_m);

  bool straight() const { return straight_; }
  // Signed turn radius R (m, + left); infinite when straight.
  double radius_m() const { return radius_m_; }
  double length_m() const { return length_m_; }
  // The lateral extent of the path: lateral_m in [-right_m(), left_m()].
  double left_m() const { return left_m_; }
  double right_m() const { return right_m_; }

  PathCoordinates Locate(const Eigen::Vector2d& p) const;
  // Whether a point's lateral offset lies within the band widened by extra_m on both sides.
  bool InBand(const PathCoordinates& c, double extra_m) const;
  // Whether p is in the path: in the band and 0 <= ahead_m <= length_m.
  bool Contains(const Eigen::Vector2d& p) const;
  // d(s, lateral) / dp at p: row 0 the gradient of s, row 1 that of lateral (for projecting a
  // position covariance onto the path's axes).
  Eigen::Matrix2d Jacobian(const Eigen::Vector2d& p) const;

 private:
  // The angle about c (rad, in (-pi, pi]) from the rear axle to p, and p's radius about c.
  double Angle(const Eigen::Vector2d& p) const;
  double Radius(const Eigen::Vector2d& p) const;
  // The angle of the outline's leading edge at radius rho about c.
  double FrontAngle(double rho_m) const;

  bool straight_ = true;
  double radius_m_ = 0;
  double abs_radius_m_ = 0;
  double half_width_m_ = 0;  // vehicle half width plus the lateral margin
  double front_m_ = 0;
  double length_m_ = 0;
  double left_m_ = 0, right_m_ = 0;
};

}  // namespace tofir::detector
