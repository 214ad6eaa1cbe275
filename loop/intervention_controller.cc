#include "loop/intervention_controller.h"

#include <algorithm>

namespace tofir::loop {

void InterventionController::OnAlert(sim::AlertLevel level, double time_s) {
  driver_.OnAlert(level, time_s);
}

void InterventionController::Intervene(double time_s) {
  automatic_brake_s_ = std::min(automatic_brake_s_, time_s + actuation_s_);
}

sim::VehicleCommand InterventionController::Command(const sim::VehicleState& state) {
  if (state.time_s >= automatic_brake_s_) return {0.0, 1.0};
  return driver_.Command(state);
}

double InterventionController::brake_start_s() const {
  return std::min(automatic_brake_s_, driver_.brake_start_s());
}

}  // namespace tofir::loop
