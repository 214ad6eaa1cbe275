// Dead reckoning against the unicycle's closed forms: a straight line, a circle of radius v/ω,
// and the drift a gyro bias gives.
#include "detector/ego/dead_reckoning.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"

namespace tofir::detector {
namespace {

TEST(DeadReckoning, CircleOfRadiusVOverOmega) {
  // v = 2 m/s, ω = 0.2 rad/s: after t the pose is (R sin ωt, R (1 - cos ωt)), R = 10 m. The
  // midpoint rule is exact for a constant-curvature arc's chord direction, so only the chord
  // vs arc length differs: 2 R sin(ωΔt/2) vs v Δt, a relative 1e-6 at Δt = 0.01 s.
  DeadReckoning ego;
  for (int k = 0; k <= 1000; ++k) ego.Add({0.01 * k, 2.0, 0.2});
  const double t = 10.0, R = 10.0;
  const Pose2 p = ego.PoseAt(t);
  EXPECT_NEAR(p.yaw_rad, 0.2 * t, 1e-12);
  EXPECT_NEAR(p.x_m, R * std::sin(0.2 * t), 1e-4);
  EXPECT_NEAR(p.y_m, R * (1 - std::cos(0.2 * t)), 1e-4);
  // Between readings and after the last one.
  EXPECT_NEAR(ego.PoseAt(5.005).yaw_rad, 0.2 * 5.005, 1e-12);
  EXPECT_NEAR(ego.PoseAt(10.5).yaw_rad, 0.2 * 10.5, 1e-12);
}

TEST(DeadReckoning, GyroBiasDriftsLaterally) {
  // A straight drive at 3 m/s read with a 0.0005 rad/s bias: after d = 30 m (10 s) the lateral
  // error is b d² / (2 v) = 0.0005 · 900 / 6 = 0.075 m.
  DeadReckoning ego;
  for (int k = 0; k <= 1000; ++k) ego.Add({0.01 * k, 3.0, 0.0005});
  const Pose2 p = ego.PoseAt(10.0);
  EXPECT_NEAR(p.y_m, 0.075, 1e-4);
  EXPECT_NEAR(p.x_m, 30.0, 1e-3);
}

TEST(DeadReckoning, ReadingsMustIncrease) {
  DeadReckoning ego;
  ego.Add({1.0, 1.0, 0.0});
  EXPECT_THROW(ego.Add({1.0, 1.0, 0.0}), core::Error);
}

}  // namespace
}  // namespace tofir::detector
