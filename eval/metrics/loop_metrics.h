// The closed loop's outcome (docs/closed_loop.md "events.json"): what the loop saw and did,
// scored against ground truth after the run. The loop never sees any of this truth.
//
// A detection or track belongs to a person when its ground position lies within
// kAssociationRadius_m of the person's true box centre (the nearest person wins); a person is
// visible to a sensor in a frame when at least kVisiblePixels of the sensor's ground-truth
// instance image show them.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "detector/safety/collision_assessment.h"
#include "loop/closed_loop.h"

namespace tofir::eval {

constexpr double kAssociationRadius_m = 1.0;
constexpr int kVisiblePixels = 20;

// One person's truth at a loop step, in the odometry frame O (the vehicle frame at t = 0).
struct PersonTruth {
  Eigen::Vector2d position_O = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity_O = Eigen::Vector2d::Zero();
  double range_m = 0;         // horizontal distance from the rig
  std::vector<bool> visible;  // per rig sensor (false when it did not expose)
  // Truly in the vehicle's swept path, or entering it within the safety horizon (the collision
  // assessment on the true positions, velocities and vehicle motion).
  bool in_path_within_horizon = false;
  // The true time to collision from that assessment (infinite: no contact within the horizon).
  double ttc_s = std::numeric_limits<double>::infinity();
};

struct StepTruth {
  double time_s = 0;
  std::vector<PersonTruth> people;  // scenario order
};

// An alert's onset: the level rose at this step.
struct AlertEvent {
  double time_s = 0;  // when it reaches the controller
  double detection_time_s = 0;
  detector::AlertLevel level = detector::AlertLevel::kNone;
  int track_id = -1;
  double ttc_s = 0, distance_m = 0;
};

struct LoopOutcomeInput {
  std::vector<std::string> people;   // names, scenario order
  std::vector<std::string> sensors;  // rig sensor names
  std::vector<loop::LoopStep> steps;
  std::vector<StepTruth> truth;  // one per step, same order
  std::vector<AlertEvent> alerts;
};

// The per-person, per-alert and false-alert parts of events.json.
nlohmann::json PeopleOutcomeJson(const LoopOutcomeInput& input);
nlohmann::json AlertsJson(const LoopOutcomeInput& input);

}  // namespace tofir::eval
