// The camera's pose within one ToF bucket: slerp and lerp between the bucket's ends, its
// small-angle form included.
#include "sensor_models/tof/tof_bucket_motion.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

namespace tofir::sensors::internal {
namespace {

core::Transform Pose(const core::Vec3& axis, double angle, const core::Vec3& t) {
  core::Transform X = core::Transform::Identity();
  X.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  X.translation() = t;
  return X;
}

// The angle between two rotations, rad.
double AngleBetween(const core::Mat3& a, const core::Mat3& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

TEST(BucketMotionTest, FollowsTheSlerpWithinItsStatedBound) {
  const core::Transform X_b = Pose(core::Vec3(0.3, -1, 0.2), 0.7, core::Vec3(1, 2, 3));
  // Turns within a bucket from a still camera to a fast spin: 0.1 rad takes the slerp itself.
  for (double turn : {0.0, 1e-4, 1.2e-3, 9.9e-3, 0.1}) {
    const core::Transform X_e =
        Pose(core::Vec3(1, 0.5, -0.4), turn, core::Vec3(0.03, -0.01, 0.02)) * X_b;
    const BucketMotion motion(X_b, X_e);
    const Eigen::Quaterniond q_b(X_b.linear()), q_e(X_e.linear());
    for (double t : {0.0, 0.1, 0.25, 0.5, 0.77, 1.0}) {
      const core::Transform X = motion.At(t);
      const double bound = turn * turn * turn / 200 + 1e-14;
      EXPECT_LE(AngleBetween(X.linear(), q_b.slerp(t, q_e).toRotationMatrix()), bound)
          << turn << " " << t;
      EXPECT_LT((X.linear().transpose() * X.linear() - core::Mat3::Identity()).norm(), 1e-14);
      EXPECT_LT((X.translation() - ((1 - t) * X_b.translation() + t * X_e.translation())).norm(),
                1e-15);
    }
    EXPECT_LE(AngleBetween(motion.AtCornerTime().linear(), motion.At(kCornerTime).linear()), 0);
  }
}

TEST(BucketMotionTest, TakesTheShorterWayRoundWhenTheQuaternionsHaveOppositeSigns) {
  // q and -q are one rotation: a blend of q_b with -q_e must not pass through the far side.
  // Half turns about two axes 1.4 mrad apart: Eigen's matrix-to-quaternion conversion makes a
  // different component positive for each, and the quaternions come out on opposite sides.
  const core::Transform X_b = Pose(core::Vec3(1, -1.001, 0), core::kPi, core::Vec3::Zero());
  const core::Transform X_e = Pose(core::Vec3(1.001, -1, 0), core::kPi, core::Vec3::Zero());
  ASSERT_LT(Eigen::Quaterniond(X_b.linear()).dot(Eigen::Quaterniond(X_e.linear())), 0.0);
  const double turn = AngleBetween(X_b.linear(), X_e.linear());
  ASSERT_LT(turn, 2.1e-3);
  const BucketMotion motion(X_b, X_e);
  EXPECT_NEAR(AngleBetween(X_b.linear(), motion.At(0.5).linear()), turn / 2, 1e-12);
  EXPECT_NEAR(AngleBetween(X_e.linear(), motion.At(0.25).linear()), 0.75 * turn,
              turn * turn * turn / 200);
}

}  // namespace
}  // namespace tofir::sensors::internal
