// The swept path's coordinates: straight closed forms, and on an arc an independent check by
// moving the vehicle's outline rigidly about the turn centre.
#include "detector/safety/swept_path.h"

#include <gtest/gtest.h>

#include <cmath>

#include <Eigen/Geometry>

namespace tofir::detector {
namespace {

// A 2 m wide vehicle whose bumper is 3 m ahead of its rear axle, with a 0.5 m margin: the
// widened half width is w = 1 + 0.5 = 1.5 m.
const VehicleGeometry kGeometry{2.0, 3.0};
constexpr double kMargin_m = 0.5;
constexpr double kHalfWidth_m = 1.5;

TEST(SweptPath, StraightCoordinatesAreTheVehicleAxes) {
  const SweptPath path({2.0, 0.0}, kGeometry, kMargin_m, 11.0);
  ASSERT_TRUE(path.straight());
  const PathCoordinates c = path.Locate({7.0, -1.2});
  EXPECT_DOUBLE_EQ(c.s_m, 7.0);
  EXPECT_DOUBLE_EQ(c.lateral_m, -1.2);
  EXPECT_DOUBLE_EQ(c.ahead_m, 4.0);  // 7 - 3 m of front
  EXPECT_TRUE(path.Contains({7.0, -1.49}));
  EXPECT_FALSE(path.Contains({7.0, -1.51}));                  // outside the 1.5 m half band
  EXPECT_TRUE(path.InBand(path.Locate({7.0, -1.51}), 0.02));  // ... inside it widened by 2 cm
  EXPECT_FALSE(path.Contains({2.9, 0.0}));                    // beside the front: not ahead
  EXPECT_TRUE(path.Contains({3.0 + 11.0, 0.0}));              // the far end
  EXPECT_FALSE(path.Contains({3.0 + 11.01, 0.0}));            // beyond it
  EXPECT_EQ(path.Jacobian({7.0, 1.0}), Eigen::Matrix2d::Identity());
}

// A tiny yaw rate leaves the path straight: 1e-4 rad/s at 2 m/s is a curvature of 5e-5 /m,
// which leaves the tangent by 5e-5 * 11^2 / 2 = 3 mm over 11 m, under the 1 cm threshold; 1e-3
// rad/s leaves it by 3 cm.
TEST(SweptPath, TinyYawRateIsStraight) {
  EXPECT_TRUE(SweptPath({2.0, 1e-4}, kGeometry, kMargin_m, 11.0).straight());
  EXPECT_FALSE(SweptPath({2.0, 1e-3}, kGeometry, kMargin_m, 11.0).straight());
  EXPECT_TRUE(SweptPath({0.0, 0.5}, kGeometry, kMargin_m, 1.0).straight());  // turning on the spot
}

// v = 2 m/s, omega = 0.2 rad/s: R = 10 m to the left, centre c = (0, 10). The inner edge is the
// side at radius 10 - 1.5 = 8.5 m, the outer the front corner at hypot(11.5, 3) = 11.885 m.
TEST(SweptPath, ArcBandAndAPersonOnTheArcOrOnTheTangent) {
  const SweptPath path({2.0, 0.2}, kGeometry, kMargin_m, 11.0);
  ASSERT_FALSE(path.straight());
  EXPECT_DOUBLE_EQ(path.radius_m(), 10.0);
  EXPECT_DOUBLE_EQ(path.left_m(), kHalfWidth_m);
  EXPECT_NEAR(path.right_m(), std::hypot(11.5, 3.0) - 10.0, 1e-12);

  // On the centreline at 0.9 rad about c: p = (10 sin 0.9, 10 (1 - cos 0.9)). The bumper meets
  // radius 10 at asin(3 / 10) = 0.30469 rad, so the vehicle travels 10 (0.9 - 0.30469) = 5.953 m.
  const Eigen::Vector2d on_arc(10 * std::sin(0.9), 10 * (1 - std::cos(0.9)));
  const PathCoordinates c = path.Locate(on_arc);
  EXPECT_NEAR(c.s_m, 9.0, 1e-12);
  EXPECT_NEAR(c.lateral_m, 0.0, 1e-12);
  EXPECT_NEAR(c.ahead_m, 10 * (0.9 - std::asin(0.3)), 1e-12);
  EXPECT_TRUE(path.Contains(on_arc));

  // The same x on the straight tangent: radius hypot(7.833, 10) = 12.703 m, 2.70 m right of the
  // centreline, beyond the 1.885 m outer edge; a straight path would contain it.
  const Eigen::Vector2d on_tangent(on_arc.x(), 0.0);
  EXPECT_NEAR(path.Locate(on_tangent).lateral_m, 10 - std::hypot(on_arc.x(), 10.0), 1e-12);
  EXPECT_FALSE(path.Contains(on_tangent));
  EXPECT_TRUE(SweptPath({2.0, 0.0}, kGeometry, kMargin_m, 11.0).Contains(on_tangent));
}

// Where the widened outline is after the rear axle has travelled `travel_m` on the arc of radius
// R (signed): p in the vehicle frame of then, by rotating the ground about c = (0, R).
Eigen::Vector2d InVehicleAfter(const Eigen::Vector2d& p, double radius_m, double travel_m) {
  const Eigen::Vector2d c(0, radius_m);
  const double heading = travel_m / radius_m;
  return Eigen::Rotation2Dd(-heading) * (p - c) + c;
}

// ahead_m is the travel after which p lies on the outline's leading edge (the bumper x = front
// with |y| <= w, or the inner side |y| = w for radii the bumper misses), checked by moving the
// outline for points across the band, left and right turns.
TEST(SweptPath, AheadIsWhereTheMovingOutlineMeetsThePoint) {
  int checked = 0;
  for (const double radius_m : {10.0, -10.0, 4.0, -4.0}) {
    const double side = radius_m > 0 ? 1.0 : -1.0;
    const SweptPath path({2.0, 2.0 / radius_m}, kGeometry, kMargin_m, 11.0);
    for (const double lateral_m : {1.45, 1.0, 0.0, -1.0, -1.45, -1.8}) {
      for (const double phi : {0.7, 1.2, 2.0}) {
        const double rho_m = std::abs(radius_m) - side * lateral_m;
        const Eigen::Vector2d p(rho_m * std::sin(phi), radius_m - side * rho_m * std::cos(phi));
        const PathCoordinates c = path.Locate(p);
        EXPECT_NEAR(c.lateral_m, lateral_m, 1e-12);
        // Outside the band, or beside the front already (R = 4 m: the bumper is at 0.85 rad).
        if (!path.InBand(c, 0.0) || c.ahead_m <= 0) continue;
        ++checked;
        const Eigen::Vector2d q = InVehicleAfter(p, radius_m, c.ahead_m);
        const bool on_bumper = std::abs(q.x() - 3.0) < 1e-9 && std::abs(q.y()) <= kHalfWidth_m;
        const bool on_inner_side =
            std::abs(q.y() - side * kHalfWidth_m) < 1e-9 && q.x() >= 0 && q.x() <= 3.0;
        EXPECT_TRUE(on_bumper || on_inner_side) << "R " << radius_m << " lateral " << lateral_m
                                                << " phi " << phi << ": q " << q.transpose();
        // 1 cm of travel earlier the point is still outside the outline, ahead of it.
        const Eigen::Vector2d before = InVehicleAfter(p, radius_m, c.ahead_m - 0.01);
        EXPECT_TRUE(before.x() > 3.0 || std::abs(before.y()) > kHalfWidth_m);
      }
    }
  }
  EXPECT_EQ(checked, 64);  // of the 72 points; 24 of them meet the inner side first
}

// The Jacobian of (s, lateral) against central differences (step 1e-6 m: the error is
// O(step^2) ~ 1e-12 in the second derivative's units, the rounding 1e-16 / 1e-6 = 1e-10).
TEST(SweptPath, JacobianMatchesFiniteDifferences) {
  for (const double radius_m : {10.0, -6.0}) {
    const SweptPath path({2.0, 2.0 / radius_m}, kGeometry, kMargin_m, 11.0);
    const Eigen::Vector2d p(6.0, 0.7);
    const Eigen::Matrix2d jacobian = path.Jacobian(p);
    constexpr double kStep_m = 1e-6;
    for (int axis = 0; axis < 2; ++axis) {
      const Eigen::Vector2d dp = kStep_m * Eigen::Vector2d::Unit(axis);
      const PathCoordinates hi = path.Locate(p + dp), lo = path.Locate(p - dp);
      EXPECT_NEAR(jacobian(0, axis), (hi.s_m - lo.s_m) / (2 * kStep_m), 1e-8);
      EXPECT_NEAR(jacobian(1, axis), (hi.lateral_m - lo.lateral_m) / (2 * kStep_m), 1e-8);
    }
  }
}

}  // namespace
}  // namespace tofir::detector
