// Collision assessment against hand calculations: the required stopping distances, time to
// enter and time to collision of standing, crossing, parallel and receding people, a curved
// path, the zones as the distance shrinks, tentative tracks and a standing vehicle; a reversing
// vehicle against a brute-force motion of its outline.
#include "detector/safety/collision_assessment.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "core/error.h"

namespace tofir::detector {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Events are refined by bisection to 1e-9 s; at 2 m/s that is 2e-9 m.
constexpr double kTime_s = 1e-8;
constexpr double kDistance_m = 1e-7;

// A 2 m wide vehicle, bumper 3 m ahead of the rear axle; with the default 0.5 m margin the path
// is 1.5 m to each side of the centreline.
const VehicleGeometry kGeometry{2.0, 3.0};

VehicleTrack Person(double x_m, double y_m, double vx_mps = 0, double vy_mps = 0) {
  VehicleTrack track;
  track.id = 7;
  track.position_m = {x_m, y_m};
  track.velocity_mps = {vx_mps, vy_mps};
  track.confirmed = true;
  return track;
}

TrackAssessment AssessOne(const VehicleMotion& motion, const VehicleTrack& track,
                          const SafetyConfig& config = {}) {
  const CollisionAssessment assessment = AssessCollisions(motion, kGeometry, config, {track});
  EXPECT_EQ(assessment.tracks.size(), 1u);
  return assessment.tracks.at(0);
}

// Defaults: t_detect = t_decide = 0.1 s, t_actuate = 0.3 s, reaction 1 s, a = 3 m/s², D0 = 1 m.
//   v = 2 m/s: intervention 2 (0.1 + 0.1 + 0.3) + 4 / 6 + 1 = 1 + 0.6667 + 1 = 2.6667 m
//              warning      2 (0.1 + 0.1 + 1.0) + 4 / 6 + 1 = 2.4 + 0.6667 + 1 = 4.0667 m
//   v = 3 m/s, a = 2.5, delay 0.5, D0 = 1.5: 1.5 + 9 / 5 + 1.5 = 4.8 m
//   v = 0: D0 alone.
TEST(CollisionAssessment, RequiredStoppingDistanceByHand) {
  const SafetyConfig config;
  EXPECT_NEAR(InterventionDistance(config, 2.0), 1.0 + 4.0 / 6.0 + 1.0, 1e-12);
  EXPECT_NEAR(WarningDistance(config, 2.0), 2.4 + 4.0 / 6.0 + 1.0, 1e-12);
  EXPECT_NEAR(RequiredStoppingDistance(3.0, 0.5, 2.5, 1.5), 4.8, 1e-12);
  EXPECT_DOUBLE_EQ(InterventionDistance(config, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(WarningDistance(config, 0.0), 1.0);
}

TEST(CollisionAssessment, ValidateNamesTheField) {
  EXPECT_NO_THROW(SafetyConfig{}.Validate());
  SafetyConfig config;
  config.brake_decel_mps2 = 0;
  EXPECT_THROW(config.Validate(), core::Error);
  config = {};
  config.horizon_s = std::nan("");
  EXPECT_THROW(config.Validate(), core::Error);
  config = {};
  config.lateral_margin_m = -0.1;
  try {
    config.Validate();
    FAIL() << "no error";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("safety.lateral_margin_m"), std::string::npos);
  }
}

// Standing 5 m ahead of the bumper at x = 8, 0.3 m left: in the path now; the front closes the
// 5 m at 2 m/s, TTC = 2.5 s, after 5 m of travel.
TEST(CollisionAssessment, StandingInThePath) {
  const TrackAssessment a = AssessOne({2.0, 0.0}, Person(8.0, 0.3));
  EXPECT_TRUE(a.in_path);
  EXPECT_EQ(a.time_to_enter_s, 0.0);
  EXPECT_NEAR(a.ahead_m, 5.0, 1e-12);
  EXPECT_NEAR(a.ttc_s, 2.5, kTime_s);
  EXPECT_NEAR(a.distance_m, 5.0, kDistance_m);
  EXPECT_EQ(a.level, AlertLevel::kAwareness);  // 5 m > the 4.07 m warning distance
}

// Crossing from the right at 1 m/s, 6 m ahead of the bumper at x = 9, y0 = -4:
//   t_enter = (|y0| - half_width) / |vy| = (4 - 1.5) / 1 = 2.5 s;
//   the longitudinal gap 6 - 2 t closes at t = 3 s, when y = -4 + 3 = -1 is inside the band:
//   TTC = 3 s, distance 6 m.
TEST(CollisionAssessment, CrossingAtConstantSpeed) {
  const TrackAssessment a = AssessOne({2.0, 0.0}, Person(9.0, -4.0, 0.0, 1.0));
  EXPECT_FALSE(a.in_path);
  EXPECT_NEAR(a.time_to_enter_s, 2.5, kTime_s);
  EXPECT_NEAR(a.ttc_s, 3.0, kTime_s);
  EXPECT_NEAR(a.distance_m, 6.0, kDistance_m);
  EXPECT_EQ(a.level, AlertLevel::kAwareness);
}

// Crossing too late: starting at y0 = -6 the person enters at (6 - 1.5) / 1 = 4.5 s, when the
// front (gap 6 - 2 t = -3) has passed: it enters the band behind the front, never the path ahead.
TEST(CollisionAssessment, CrossingBehindTheFrontNeverEnters) {
  const TrackAssessment a = AssessOne({2.0, 0.0}, Person(9.0, -6.0, 0.0, 1.0));
  EXPECT_EQ(a.time_to_enter_s, kInf);
  EXPECT_EQ(a.ttc_s, kInf);
  EXPECT_EQ(a.level, AlertLevel::kNone);
}

// Walking parallel 3 m left (outside the 1.5 m half band) towards the vehicle: never enters.
TEST(CollisionAssessment, WalkingParallelOutsideNeverEnters) {
  const TrackAssessment a = AssessOne({2.0, 0.0}, Person(8.0, 3.0, -1.0, 0.0));
  EXPECT_FALSE(a.in_path);
  EXPECT_EQ(a.time_to_enter_s, kInf);
  EXPECT_EQ(a.ttc_s, kInf);
  EXPECT_EQ(a.distance_m, kInf);
  EXPECT_EQ(a.level, AlertLevel::kNone);
}

// 3 m ahead walking away at 3 m/s, faster than the vehicle's 2 m/s: the gap 3 + t grows, the
// front never reaches them; they stay in the path (awareness) and are beyond D0.
TEST(CollisionAssessment, WalkingAwayFasterIsNeverReached) {
  const TrackAssessment a = AssessOne({2.0, 0.0}, Person(6.0, 0.0, 3.0, 0.0));
  EXPECT_TRUE(a.in_path);
  EXPECT_EQ(a.time_to_enter_s, 0.0);
  EXPECT_EQ(a.ttc_s, kInf);
  EXPECT_EQ(a.level, AlertLevel::kAwareness);
}

// Walking towards the vehicle at 1 m/s, 6 m ahead: the gap closes at 2 + 1 m/s, TTC = 2 s, after
// the vehicle's 4 m of travel: within the 4.07 m warning distance.
TEST(CollisionAssessment, OncomingClosesAtTheSumOfSpeeds) {
  const TrackAssessment a = AssessOne({2.0, 0.0}, Person(9.0, 0.0, -1.0, 0.0));
  EXPECT_NEAR(a.ttc_s, 2.0, kTime_s);
  EXPECT_NEAR(a.distance_m, 4.0, kDistance_m);
  EXPECT_EQ(a.level, AlertLevel::kWarning);
}

// R = v / omega = 2 / 0.2 = 10 m to the left. Standing on the centreline at 0.9 rad about the
// centre: the bumper meets radius 10 m at asin(3 / 10), so the vehicle travels
// 10 (0.9 - asin 0.3) = 5.953 m, TTC = 5.953 / 2 = 2.977 s. At the same x on the straight tangent
// (y = 0) the person is 2.70 m right of the arc, outside it: never reached.
TEST(CollisionAssessment, CurvedPath) {
  const double x_m = 10 * std::sin(0.9);
  const TrackAssessment on_arc = AssessOne({2.0, 0.2}, Person(x_m, 10 * (1 - std::cos(0.9))));
  const double travel_m = 10 * (0.9 - std::asin(0.3));
  EXPECT_TRUE(on_arc.in_path);
  EXPECT_NEAR(on_arc.ttc_s, travel_m / 2, kTime_s);
  EXPECT_NEAR(on_arc.distance_m, travel_m, kDistance_m);

  const TrackAssessment on_tangent = AssessOne({2.0, 0.2}, Person(x_m, 0.0));
  EXPECT_FALSE(on_tangent.in_path);
  EXPECT_EQ(on_tangent.time_to_enter_s, kInf);
  EXPECT_EQ(on_tangent.ttc_s, kInf);
  EXPECT_EQ(on_tangent.level, AlertLevel::kNone);
}

// On the same arc a person walking outwards from the centreline (radially, 0.5 m/s): checked by
// moving the vehicle instead, rigidly about the centre c = (0, 10) by the heading omega t. At the
// TTC the person is on the bumper (x = 3 m in the vehicle frame of then, |y| <= 1.5 m), 10 ms
// earlier still ahead of it.
TEST(CollisionAssessment, CurvedPathContactIsOnTheMovingBumper) {
  const double phi = 0.9;
  const Eigen::Vector2d c(0, 10);
  const Eigen::Vector2d outward(std::sin(phi), -std::cos(phi));
  const VehicleTrack person =
      Person(10 * std::sin(phi), 10 * (1 - std::cos(phi)), 0.5 * outward.x(), 0.5 * outward.y());
  const TrackAssessment a = AssessOne({2.0, 0.2}, person);
  ASSERT_TRUE(std::isfinite(a.ttc_s));
  const auto in_vehicle = [&](double t_s) {
    const Eigen::Vector2d p = person.position_m + person.velocity_mps * t_s;
    return Eigen::Vector2d(Eigen::Rotation2Dd(-0.2 * t_s) * (p - c) + c);
  };
  const Eigen::Vector2d q = in_vehicle(a.ttc_s);
  EXPECT_NEAR(q.x(), 3.0, 1e-7);  // 1e-9 s of bisection at under 3 m/s relative
  EXPECT_LE(std::abs(q.y()), 1.5);
  EXPECT_GT(in_vehicle(a.ttc_s - 0.01).x(), 3.0);
  EXPECT_NEAR(a.distance_m, 2.0 * a.ttc_s, 1e-12);
}

// A person standing on the centreline `gap` ahead of the bumper at 2 m/s. The path covers the
// horizon's travel plus D0, 2 * 5 + 1 = 11 m; the zones start at the hand-calculated 4.0667 m
// (warning) and 2.6667 m (intervention); 1 cm either side of each.
TEST(CollisionAssessment, ZonesAsTheDistanceShrinks) {
  const auto level_at = [](double gap_m) {
    return AssessOne({2.0, 0.0}, Person(3.0 + gap_m, 0.0)).level;
  };
  const double warning_m = 2.4 + 4.0 / 6.0 + 1.0;
  const double intervention_m = 1.0 + 4.0 / 6.0 + 1.0;
  EXPECT_EQ(level_at(11.01), AlertLevel::kNone);
  EXPECT_EQ(level_at(10.99), AlertLevel::kAwareness);  // in the path, TTC 5.5 s beyond horizon
  EXPECT_EQ(level_at(8.0), AlertLevel::kAwareness);
  EXPECT_EQ(level_at(warning_m + 0.01), AlertLevel::kAwareness);
  EXPECT_EQ(level_at(warning_m - 0.01), AlertLevel::kWarning);
  EXPECT_EQ(level_at(intervention_m + 0.01), AlertLevel::kWarning);
  EXPECT_EQ(level_at(intervention_m - 0.01), AlertLevel::kIntervention);
  EXPECT_EQ(level_at(0.5), AlertLevel::kIntervention);
}

// The driver's and the machine's delays set the zones: a slower driver widens the warning zone
// only. Reaction 2 s at 2 m/s: warning 2 (0.1 + 0.1 + 2) + 0.6667 + 1 = 6.0667 m.
TEST(CollisionAssessment, DriverReactionWidensTheWarningZone) {
  SafetyConfig config;
  config.driver_reaction_s = 2.0;
  const CollisionAssessment a = AssessCollisions({2.0, 0.0}, kGeometry, config, {Person(9.0, 0)});
  EXPECT_NEAR(a.warning_distance_m, 4.4 + 4.0 / 6.0 + 1.0, 1e-12);
  EXPECT_EQ(a.level, AlertLevel::kWarning);  // 6 m ahead
}

TEST(CollisionAssessment, AlertLevelNames) {
  EXPECT_STREQ(AlertLevelName(AlertLevel::kNone), "none");
  EXPECT_STREQ(AlertLevelName(AlertLevel::kAwareness), "awareness");
  EXPECT_STREQ(AlertLevelName(AlertLevel::kWarning), "warning");
  EXPECT_STREQ(AlertLevelName(AlertLevel::kIntervention), "intervention");
}

TEST(CollisionAssessment, TentativeTracksNeverAlert) {
  VehicleTrack track = Person(3.5, 0.0);  // 0.5 m ahead of the bumper
  track.confirmed = false;
  const CollisionAssessment a = AssessCollisions({2.0, 0.0}, kGeometry, {}, {track});
  EXPECT_TRUE(a.tracks.empty());
  EXPECT_EQ(a.level, AlertLevel::kNone);
  EXPECT_EQ(a.track_id, -1);
}

// A standing vehicle's path is the D0 band ahead of the bumper (no travel within the horizon):
// 1.5 m ahead is beyond it and gives nothing; 0.8 m ahead is inside it and gives an intervention
// (the stop zone: the machine must not move off into a person), though no contact is predicted.
TEST(CollisionAssessment, StandingVehicleStopsOnlyInsideD0) {
  const TrackAssessment beyond = AssessOne({0.0, 0.0}, Person(3.0 + 1.5, 0.0));
  EXPECT_FALSE(beyond.in_path);
  EXPECT_EQ(beyond.level, AlertLevel::kNone);
  const TrackAssessment inside = AssessOne({0.0, 0.0}, Person(3.0 + 0.8, 0.0));
  EXPECT_TRUE(inside.in_path);
  EXPECT_EQ(inside.ttc_s, kInf);
  EXPECT_EQ(inside.level, AlertLevel::kIntervention);
}

// Position uncertainty widens the band by k sigma: 1.6 m left is 0.1 m outside the band, but
// with sigma_y = 0.1 m and k = 2 the band reaches 1.7 m. Along the path it shortens the distance:
// 2.8 m ahead (a warning) with sigma_x = 0.1 m counts as 2.6 m, within the 2.6667 m
// intervention distance.
TEST(CollisionAssessment, UncertaintyIsConservative) {
  VehicleTrack beside = Person(8.0, 1.6);
  EXPECT_FALSE(AssessOne({2.0, 0.0}, beside).in_path);
  beside.covariance_m2 = Eigen::Vector2d(0.0, 0.01).asDiagonal();
  EXPECT_TRUE(AssessOne({2.0, 0.0}, beside).in_path);

  VehicleTrack ahead = Person(3.0 + 2.8, 0.0);
  EXPECT_EQ(AssessOne({2.0, 0.0}, ahead).level, AlertLevel::kWarning);
  ahead.covariance_m2 = Eigen::Vector2d(0.01, 0.0).asDiagonal();
  EXPECT_EQ(AssessOne({2.0, 0.0}, ahead).level, AlertLevel::kIntervention);
}

// The frame's level is the highest; among equal levels the earliest contact sets it.
TEST(CollisionAssessment, OverallLevelAndTheTrackThatSetIt) {
  VehicleTrack far = Person(3.0 + 8.0, 0.0);    // awareness, TTC 4 s
  VehicleTrack near = Person(3.0 + 6.0, -0.5);  // awareness, TTC 3 s
  VehicleTrack warn = Person(3.0 + 3.5, 0.5);   // warning
  far.id = 1, near.id = 2, warn.id = 3;
  CollisionAssessment a = AssessCollisions({2.0, 0.0}, kGeometry, {}, {far, near});
  EXPECT_EQ(a.level, AlertLevel::kAwareness);
  EXPECT_EQ(a.track_id, 2);
  a = AssessCollisions({2.0, 0.0}, kGeometry, {}, {far, warn, near});
  EXPECT_EQ(a.level, AlertLevel::kWarning);
  EXPECT_EQ(a.track_id, 3);
  ASSERT_EQ(a.tracks.size(), 3u);
  EXPECT_EQ(a.tracks[1].id, 3);
}

// Where a ground point is, in the frame of a vehicle that started at the origin and drove t s at
// speed v (negative: reversing) and yaw rate w: the exact arc (or line) of the rear axle.
Eigen::Vector2d InVehicleAt(const Eigen::Vector2d& p, double v_mps, double w_rps, double t_s) {
  const double yaw = w_rps * t_s;
  const Eigen::Vector2d axle =
      std::abs(w_rps) < 1e-12
          ? Eigen::Vector2d(v_mps * t_s, 0.0)
          : Eigen::Vector2d(v_mps / w_rps * std::sin(yaw), v_mps / w_rps * (1 - std::cos(yaw)));
  return Eigen::Rotation2Dd(-yaw) * (p - axle);
}

// A reversing vehicle, straight and turning both ways: the TTC of a standing person is when the
// leading part of the moving outline, widened by the margin (x from -rear_m to the rear axle),
// first covers them, found by stepping the exact motion every 0.1 ms; people ahead of the front
// or beside the swept ground never meet it. (The trailing front's swing on a turn is outside the
// path, as the rear overhang's is driving forward: docs/closed_loop.md.) The rear bumper is 1.5 m
// behind the axle, so at -v = 2 m/s a person 4 m behind it on the centreline meets it after 2 s.
TEST(CollisionAssessment, ReversingMatchesTheMovingOutline) {
  const VehicleGeometry geometry{2.0, 3.0, 1.5};
  const double half_width_m = 1.0 + SafetyConfig{}.lateral_margin_m;
  EXPECT_NEAR(AssessCollisions({-2.0, 0.0}, geometry, {}, {Person(-5.5, 0.0)}).tracks.at(0).ttc_s,
              2.0, kTime_s);
  int met = 0, missed = 0;
  for (const double w_rps : {0.0, 0.15, -0.15, 0.4}) {
    for (const Eigen::Vector2d& p :
         {Eigen::Vector2d(-4.0, 0.3), Eigen::Vector2d(-6.0, -1.2), Eigen::Vector2d(-7.0, 1.4),
          Eigen::Vector2d(-3.0, 2.5), Eigen::Vector2d(6.0, 0.0), Eigen::Vector2d(-9.0, -3.0)}) {
      const TrackAssessment a =
          AssessCollisions({-2.0, w_rps}, geometry, {}, {Person(p.x(), p.y())}).tracks.at(0);
      double truth_s = kInf;
      for (double t = 0; t <= SafetyConfig{}.horizon_s; t += 1e-4) {
        const Eigen::Vector2d q = InVehicleAt(p, -2.0, w_rps, t);
        if (q.x() >= -geometry.rear_m && q.x() <= 0 && std::abs(q.y()) <= half_width_m) {
          truth_s = t;
          break;
        }
      }
      if (std::isfinite(truth_s)) {
        ++met;
        EXPECT_NEAR(a.ttc_s, truth_s, 2e-4) << "w " << w_rps << " p " << p.transpose();
        EXPECT_NE(a.level, AlertLevel::kNone);
      } else {
        ++missed;
        EXPECT_EQ(a.ttc_s, kInf) << "w " << w_rps << " p " << p.transpose();
      }
    }
  }
  EXPECT_EQ(met, 9);
  EXPECT_EQ(missed, 15);  // among them the person ahead of the front, for each turn
}

}  // namespace
}  // namespace tofir::detector
