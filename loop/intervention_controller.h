// The vehicle with an automatic intervention (docs/closed_loop.md "Responses"): a driver
// (sim::DriverController: warnings reach them and they act after vehicle.reaction_s) plus the
// collision-avoidance system's own brakes, which apply fully actuation_s after an intervention
// alert and hold until the end (as a proximity detection system stops the machine, MSHA 30 CFR
// 75.1732). With the `warning` response the loop gives every alert to the driver alone.
#pragma once

#include <limits>

#include "sim/vehicle_controller.h"

namespace tofir::loop {

class InterventionController : public sim::VehicleController {
 public:
  InterventionController(const core::VehicleConfig& vehicle, double actuation_s)
      : driver_(vehicle), actuation_s_(actuation_s) {}

  // Every alert (the loop's, and a scenario's scripted vehicle.brake_alert_s) reaches the
  // driver, who acts after vehicle.reaction_s.
  void OnAlert(sim::AlertLevel level, double time_s) override;
  // The collision-avoidance system's own intervention decided at time_s: full brake from
  // time_s + actuation_s on.
  void Intervene(double time_s);
  sim::VehicleCommand Command(const sim::VehicleState& state) override;
  double brake_start_s() const override;

 private:
  sim::DriverController driver_;
  double actuation_s_;
  double automatic_brake_s_ = std::numeric_limits<double>::infinity();
};

}  // namespace tofir::loop
