// The camera or an actor part over one ToF bucket's integration (docs/tof.md "Buckets"): its pose
// at ray time 0 and 1, slerp and lerp between them as Embree moves the actors.
#pragma once

#include <Eigen/Geometry>

#include <cmath>

#include "core/math.h"

namespace tofir::sensors::internal {

// Ray time of the corner rays within their bucket.
constexpr float kCornerTime = 0.5f;

// The camera (or a part) over one bucket's integration: X_b at ray time 0, X_e at 1, rotation by
// slerp and translation linearly between them (as Embree moves the actors). The quaternions, and
// the pose at kCornerTime with its inverse, are taken once per bucket rather than per ray.
class BucketMotion {
 public:
  BucketMotion() = default;
  BucketMotion(const core::Transform& X_b, const core::Transform& X_e)
      : X_b_(X_b),
        X_e_(X_e),
        still_(X_b.isApprox(X_e, 0)),
        q_b_(X_b.linear()),
        q_e_(X_e.linear()),
        dot_(q_b_.dot(q_e_)),
        X_corner_(At(kCornerTime)),
        X_corner_inv_(X_corner_.inverse()) {}

  const core::Transform& begin() const { return X_b_; }
  const core::Transform& AtCornerTime() const { return X_corner_; }
  const core::Transform& InverseAtCornerTime() const { return X_corner_inv_; }
  core::Transform At(double t) const {
    if (t <= 0 || still_) return X_b_;
    if (t >= 1) return X_e_;
    core::Transform X = core::Transform::Identity();
    X.linear() = Rotation(t);
    X.translation() = (1 - t) * X_b_.translation() + t * X_e_.translation();
    return X;
  }

 private:
  // Within a bucket the camera turns by a small angle theta: there the normalised linear blend of
  // the quaternions differs from the slerp by < theta^3 / 200 rad (4e-9 rad at kNlerpMaxAngle,
  // 1e-6 of an SR4000 pixel) at a fraction of its cost; wider turns take the slerp.
  static constexpr double kNlerpMaxAngle = 0.01;  // rad
  core::Mat3 Rotation(double t) const {
    if (std::abs(dot_) < std::cos(0.5 * kNlerpMaxAngle)) {
      return q_b_.slerp(t, q_e_).toRotationMatrix();
    }
    const double s = dot_ < 0 ? -t : t;
    Eigen::Quaterniond q;
    q.coeffs() = (1 - t) * q_b_.coeffs() + s * q_e_.coeffs();
    return q.normalized().toRotationMatrix();
  }

  core::Transform X_b_ = core::Transform::Identity(), X_e_ = core::Transform::Identity();
  bool still_ = true;
  Eigen::Quaterniond q_b_ = Eigen::Quaterniond::Identity(), q_e_ = Eigen::Quaterniond::Identity();
  double dot_ = 1;  // q_b . q_e
  core::Transform X_corner_ = core::Transform::Identity(),
                  X_corner_inv_ = core::Transform::Identity().inverse();
};

// Equal to 1e-12 in every matrix entry.
inline bool SameTransform(const core::Transform& a, const core::Transform& b) {
  return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff() < 1e-12;
}

}  // namespace tofir::sensors::internal
