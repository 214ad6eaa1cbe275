// The driver controller against closed forms: the speed profile (linear between points), the
// proportional speed law and its first-order response, a ramp's steady-state lag, the alert table
// (awareness, advisory, intervention after the reaction time) and the stopping distance
// v t_r + v^2 / (2 a) of a point-mass vehicle that obeys the commands.
#include "sim/vehicle_controller.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <tuple>

#include "core/scenario.h"

namespace tofir::sim {
namespace {

core::VehicleConfig Config() {
  core::VehicleConfig c;
  c.speed_mps = 3.0;
  c.brake_decel_mps2 = 3.0;
  c.drive_accel_mps2 = 1.0;
  c.reaction_s = 1.0;
  return c;
}

// A point-mass vehicle driven by the controller's commands: acceleration throttle a_drive minus
// brake a_brake, stopping at rest (brakes hold, they never reverse it). Semi-implicit Euler at
// kStep_s: its distance error over a stop is below one step's travel, v kStep_s.
constexpr double kStep_s = 1e-4;
struct PointMass {
  VehicleState state;
  void Step(VehicleController* controller, const core::VehicleConfig& config) {
    const VehicleCommand c = controller->Command(state);
    const double accel = c.throttle * config.drive_accel_mps2 - c.brake * config.brake_decel_mps2;
    state.speed_mps = std::max(0.0, state.speed_mps + accel * kStep_s);
    state.distance_m += state.speed_mps * kStep_s;
    state.time_s += kStep_s;
  }
  void RunUntil(double t_s, VehicleController* controller, const core::VehicleConfig& config) {
    while (state.time_s < t_s - 0.5 * kStep_s) Step(controller, config);
  }
};

TEST(TargetSpeed, FollowsTheProfileLinearlyWithSpeedBeforeAndLastAfter) {
  core::VehicleConfig c = Config();
  EXPECT_EQ(TargetSpeed(c, 5.0), 3.0);  // no profile: speed_mps
  c.speed_profile = {{2.0, 1.0}, {4.0, 2.0}, {6.0, 0.0}};
  EXPECT_EQ(TargetSpeed(c, 1.0), 3.0);  // before the first point: speed_mps
  EXPECT_EQ(TargetSpeed(c, 2.0), 1.0);  // at it: the point's
  EXPECT_DOUBLE_EQ(TargetSpeed(c, 3.0), 1.5);
  EXPECT_DOUBLE_EQ(TargetSpeed(c, 5.5), 0.5);
  EXPECT_EQ(TargetSpeed(c, 6.0), 0.0);
  EXPECT_EQ(TargetSpeed(c, 100.0), 0.0);  // after the last: the last
}

TEST(DriverController, ProportionalThrottleAndBrakeWithinTheirLimits) {
  const core::VehicleConfig c = Config();
  DriverController d(c);
  VehicleState s;
  // Asked acceleration k (target - v), as a share of the drive's or the brakes' limit (to the
  // rounding of 3.0 - 2.8 and 3.0 - 3.6 in doubles, 1e-15).
  s.speed_mps = 2.8;
  VehicleCommand cmd = d.Command(s);
  EXPECT_NEAR(cmd.throttle, DriverController::kSpeedGain_per_s * 0.2 / c.drive_accel_mps2, 1e-15);
  EXPECT_EQ(cmd.brake, 0);
  s.speed_mps = 3.6;
  cmd = d.Command(s);
  EXPECT_EQ(cmd.throttle, 0);
  EXPECT_NEAR(cmd.brake, DriverController::kSpeedGain_per_s * 0.6 / c.brake_decel_mps2, 1e-15);
  s.speed_mps = 0;  // asks 6 m/s^2 of a 1 m/s^2 drive
  EXPECT_EQ(d.Command(s).throttle, 1);
  s.speed_mps = 10;  // asks 14 m/s^2 of 3 m/s^2 brakes
  EXPECT_EQ(d.Command(s).brake, 1);
  s.speed_mps = 3.0;  // on target: neither
  cmd = d.Command(s);
  EXPECT_EQ(cmd.throttle, 0);
  EXPECT_EQ(cmd.brake, 0);
  EXPECT_TRUE(std::isinf(d.brake_start_s()));
}

// Unsaturated, the speed error decays as exp(-k t); from rest the drive's limit holds the
// acceleration at a_drive until k (target - v) falls below it.
TEST(DriverController, FirstOrderResponseAndDriveLimit) {
  const core::VehicleConfig c = Config();
  const double k = DriverController::kSpeedGain_per_s;
  {
    DriverController d(c);
    PointMass m;
    m.state.speed_mps = 2.8;
    m.RunUntil(1.0, &d, c);
    // Euler's error in exp(-k t) is about k^2 t dt / 2 relative: 2e-4 of the 0.2 m/s error.
    EXPECT_NEAR(m.state.speed_mps, 3.0 - 0.2 * std::exp(-k * 1.0), 1e-5);
  }
  {
    DriverController d(c);
    PointMass m;
    m.RunUntil(2.0, &d, c);  // saturated until v = 3 - 1 / k = 2.5 m/s, at t = 2.5 s
    EXPECT_NEAR(m.state.speed_mps, 2.0, 2 * kStep_s);
    EXPECT_NEAR(m.state.distance_m, 2.0, 2 * kStep_s * 2.0);  // a t^2 / 2
  }
}

// A ramp of slope s: the proportional law lags it by s / k in steady state.
TEST(DriverController, FollowsARampWithSteadyStateLagSlopeOverGain) {
  core::VehicleConfig c = Config();
  c.speed_mps = 0;
  c.speed_profile = {{0.0, 0.0}, {10.0, 5.0}};
  DriverController d(c);
  PointMass m;
  m.RunUntil(8.0, &d, c);
  // The transient has decayed by exp(-16); Euler adds about k dt of the lag.
  const double lag = 0.5 / DriverController::kSpeedGain_per_s;
  EXPECT_NEAR(m.state.speed_mps, TargetSpeed(c, 8.0) - lag, 1e-3 * lag);
}

TEST(DriverController, AwarenessAlertChangesNothing) {
  const core::VehicleConfig c = Config();
  DriverController d(c), plain(c);
  d.OnAlert(AlertLevel::kAwareness, 0.5);
  for (double t : {0.0, 1.0, 1.6, 5.0}) {
    for (double v : {0.0, 2.0, 3.0, 4.0}) {
      VehicleState s;
      s.time_s = t;
      s.speed_mps = v;
      EXPECT_EQ(d.Command(s).throttle, plain.Command(s).throttle);
      EXPECT_EQ(d.Command(s).brake, plain.Command(s).brake);
    }
  }
  EXPECT_TRUE(std::isinf(d.brake_start_s()));
}

TEST(DriverController, AdvisoryHalvesTheTargetAfterTheReactionTime) {
  const core::VehicleConfig c = Config();
  DriverController d(c);
  d.OnAlert(AlertLevel::kAdvisory, 2.0);
  VehicleState s;
  s.speed_mps = 3.0;
  s.time_s = 2.999;  // not yet: on target
  EXPECT_EQ(d.Command(s).brake, 0);
  s.time_s = 3.0;  // now the target is 1.5 m/s: asks k 1.5 m/s^2 of the brakes
  EXPECT_DOUBLE_EQ(d.Command(s).brake, DriverController::kSpeedGain_per_s * 1.5 / 3.0);
  EXPECT_TRUE(std::isinf(d.brake_start_s()));
  // Driven: it settles at half the speed.
  DriverController driven(c);
  driven.OnAlert(AlertLevel::kAdvisory, 0.0);
  PointMass m;
  m.state.speed_mps = 3.0;
  m.RunUntil(10.0, &driven, c);
  EXPECT_NEAR(m.state.speed_mps, 1.5, 1e-6);
}

TEST(DriverController, InterventionBrakesFullyFromAlertPlusReactionAndEarliestWins) {
  const core::VehicleConfig c = Config();
  DriverController d(c);
  d.OnAlert(AlertLevel::kIntervention, 2.0);
  d.OnAlert(AlertLevel::kIntervention, 2.5);  // a later alert does not delay the brake
  EXPECT_EQ(d.brake_start_s(), 3.0);
  VehicleState s;
  s.speed_mps = 1.0;  // too slow: before the brake the driver accelerates
  s.time_s = 2.99;
  EXPECT_GT(d.Command(s).throttle, 0);
  for (double t : {3.0, 4.0, 100.0}) {
    s.time_s = t;
    s.speed_mps = 0;  // even at rest: full brake, no throttle, until the end
    EXPECT_EQ(d.Command(s).brake, 1);
    EXPECT_EQ(d.Command(s).throttle, 0);
  }
}

// The stopping distance from the alert: v t_r + v^2 / (2 a_brake), for several speeds, brakes
// and reaction times.
TEST(DriverController, StoppingDistanceMatchesReactionPlusBrakingClosedForm) {
  for (const auto& [v, a, t_r] :
       {std::tuple{3.0, 3.0, 1.0}, std::tuple{5.0, 2.0, 0.5}, std::tuple{1.5, 6.0, 1.5}}) {
    SCOPED_TRACE(v);
    core::VehicleConfig c = Config();
    c.speed_mps = v;
    c.brake_decel_mps2 = a;
    c.reaction_s = t_r;
    DriverController d(c);
    PointMass m;
    m.state.speed_mps = v;
    const double alert_s = 1.0;
    m.RunUntil(alert_s, &d, c);
    d.OnAlert(AlertLevel::kIntervention, alert_s);
    const double start_m = m.state.distance_m;
    while (m.state.speed_mps > 0) m.Step(&d, c);
    const double expected = v * t_r + v * v / (2 * a);
    EXPECT_NEAR(m.state.distance_m - start_m, expected, 2 * v * kStep_s);
    // And the stop comes t_r + v / a after the alert.
    EXPECT_NEAR(m.state.time_s - alert_s, t_r + v / a, 2 * kStep_s);
  }
}

TEST(AlertLevel, Names) {
  EXPECT_STREQ(AlertLevelName(AlertLevel::kNone), "none");
  EXPECT_STREQ(AlertLevelName(AlertLevel::kAwareness), "awareness");
  EXPECT_STREQ(AlertLevelName(AlertLevel::kAdvisory), "advisory");
  EXPECT_STREQ(AlertLevelName(AlertLevel::kIntervention), "intervention");
}

}  // namespace
}  // namespace tofir::sim
