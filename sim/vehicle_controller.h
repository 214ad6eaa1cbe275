// The closed-loop hook (docs/architecture.md, step 4): a controller turns alerts (from a
// detector, or scripted by the scenario's vehicle.brake_alert_s) and the vehicle's state into
// throttle and brake commands for the simulated drive and brakes.
//
// DriverController is a human driver: tracks the scenario's speed profile (a proportional speed
// controller with gain kSpeedGain_per_s on the throttle, the service brake when too fast), and
// answers an alert only after `reaction_s`:
//   alert level   | after reaction_s
//   awareness     | nothing
//   advisory      | halves the target speed from then on
//   intervention  | full brake until the end (throttle off)
#pragma once

#include <limits>
#include <vector>

#include "core/scenario.h"

namespace tofir::sim {

enum class AlertLevel : int { kNone = 0, kAwareness = 1, kAdvisory = 2, kIntervention = 3 };
const char* AlertLevelName(AlertLevel level);

struct VehicleState {
  double time_s = 0;
  double speed_mps = 0;   // speed along the direction of travel (vehicle.direction)
  double distance_m = 0;  // driven from the start (along the path)
};

struct VehicleCommand {
  double throttle = 0;  // [0, 1] of the drive's limit
  double brake = 0;     // [0, 1] of the brakes' limit
};

class VehicleController {
 public:
  virtual ~VehicleController() = default;
  // An alert raised at time_s (alerts come in increasing time).
  virtual void OnAlert(AlertLevel level, double time_s) = 0;
  // The command for the step that starts at state.time_s.
  virtual VehicleCommand Command(const VehicleState& state) = 0;
  // When the controller starts braking to a stop (for an intervention alert), infinite when it
  // does not (the default); sim::Simulator reports the braking from it.
  virtual double brake_start_s() const { return std::numeric_limits<double>::infinity(); }
};

// The target speed of a vehicle config at a time: the speed profile (linear between points),
// speed_mps before its first point and without one.
double TargetSpeed(const core::VehicleConfig& config, double time_s);

class DriverController : public VehicleController {
 public:
  static constexpr double kSpeedGain_per_s = 2.0;

  explicit DriverController(const core::VehicleConfig& config);
  void OnAlert(AlertLevel level, double time_s) override;
  VehicleCommand Command(const VehicleState& state) override;

  // When the driver starts braking for an intervention alert (infinite when none).
  double brake_start_s() const override { return brake_start_s_; }

 private:
  core::VehicleConfig config_;
  double brake_start_s_;
  double slow_start_s_;
};

}  // namespace tofir::sim
