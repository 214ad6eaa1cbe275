// The collision assessment of the closed loop (docs/closed_loop.md, "Collision assessment"):
// for each confirmed track, whether the person is or will be in the vehicle's swept path
// (detector/safety/swept_path.h), when the front would reach them, and the alert level that sets,
// after ISO 21815-3 (collision warning and avoidance for earth-moving and mining machines: an
// awareness zone, a warning for the operator, then an automatic intervention) and MSHA 30 CFR
// 75.1732 (proximity detection: warn, then stop the machine before it contacts a miner).
//
// Frame: the vehicle frame (x forward, y left, origin at the rear-axle centre on the floor), m,
// m/s, s; a reversing vehicle (negative speed) is assessed in its travel frame
// (detector/safety/swept_path.h), behind its rear bumper. Tracks are predicted at constant velocity
// over the horizon; the vehicle keeps its speed and yaw rate. The required stopping distance (the
// vehicle's travel from now to standstill plus the safety distance D0) is
//   d_req = v (t_detect + t_decide + t_respond) + v^2 / (2 a) + D0,
// with t_respond = t_actuate for the automatic intervention and the driver's reaction time for
// the warning, so the warning comes first.
//
// | parameter          | units | default | range     | meaning                                |
// |--------------------|-------|---------|-----------|----------------------------------------|
// | lateral_margin_m   | m     | 0.5     | [0, 5]    | path widening on each side             |
// | safety_distance_m  | m     | 1       | [0, 20]   | D0: clearance left after stopping      |
// | detect_latency_s   | s     | 0.1     | [0, 5]    | t_detect: exposure to track (the loop) |
// | decide_latency_s   | s     | 0.1     | [0, 5]    | t_decide: track to alert               |
// | actuate_latency_s  | s     | 0.3     | [0, 5]    | t_actuate: alert to full brake         |
// | driver_reaction_s  | s     | 1       | [0, 10]   | driver's reaction: vehicle.reaction_s  |
// | brake_decel_mps2   | m/s²  | 3       | (0, 15]   | a: vehicle.brake_decel_mps2            |
// | horizon_s          | s     | 5       | (0, 60]   | prediction horizon                     |
// | position_sigmas    | -     | 2       | [0, 5]    | k: uncertainty widening, k sigma       |
#pragma once

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "core/config_schema.h"
#include "detector/safety/swept_path.h"

namespace tofir::detector {

// The detector's alert levels (sim/ has its own; the loop maps them).
enum class AlertLevel : int { kNone = 0, kAwareness = 1, kWarning = 2, kIntervention = 3 };
const char* AlertLevelName(AlertLevel level);

// The scenario's detector.safety section lists the keys of Visit (core/config_schema.h); the
// loop sets detect_latency_s (its latency), driver_reaction_s (vehicle.reaction_s) and
// brake_decel_mps2 (what the vehicle's brakes reach).
struct SafetyConfig {
  double lateral_margin_m = 0.5;
  double safety_distance_m = 1.0;
  double detect_latency_s = 0.1;
  double decide_latency_s = 0.1;
  double actuate_latency_s = 0.3;
  double driver_reaction_s = 1.0;
  double brake_decel_mps2 = 3.0;
  double horizon_s = 5.0;
  double position_sigmas = 2.0;
  core::Location where;

  template <class V>
  void Visit(V* v) {
    v->Number("lateral_margin_m", &lateral_margin_m, "m", core::Range::Closed(0, 5),
              "path widening on each side");
    v->Number("safety_distance_m", &safety_distance_m, "m", core::Range::Closed(0, 20),
              "D0: clearance left after stopping");
    v->Number("decide_latency_s", &decide_latency_s, "s", core::Range::Closed(0, 5),
              "t_decide: track to alert");
    v->Number("actuate_latency_s", &actuate_latency_s, "s", core::Range::Closed(0, 5),
              "t_actuate: alert to full automatic brake");
    v->Number("horizon_s", &horizon_s, "s", core::Range{0, 60, true, false}, "prediction horizon");
    v->Number("position_sigmas", &position_sigmas, "—", core::Range::Closed(0, 5),
              "k: the path widened by k σ of a track's position");
  }
  std::optional<core::ConfigProblem> CrossKeyProblem() const { return std::nullopt; }
  // Throws core::Error naming the field when out of range.
  void Validate() const;
};

// d_req = v delay + v^2 / (2 a) + D0 (m) for v >= 0 (m/s), delay >= 0 (s), a > 0 (m/s²).
double RequiredStoppingDistance(double speed_mps, double delay_s, double decel_mps2,
                                double safety_distance_m);
// d_req with t_actuate (the intervention's) and with the driver's reaction (the warning's).
double InterventionDistance(const SafetyConfig& config, double speed_mps);
double WarningDistance(const SafetyConfig& config, double speed_mps);

// A track expressed in the vehicle frame.
struct VehicleTrack {
  int id = 0;
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();   // over ground, in vehicle axes
  Eigen::Matrix2d covariance_m2 = Eigen::Matrix2d::Zero();  // of position_m
  bool confirmed = false;
};

// One confirmed track's assessment. Times are from now; infinity means not within the horizon.
struct TrackAssessment {
  int id = 0;
  bool in_path = false;        // now
  double ahead_m = 0;          // now: the vehicle's travel until its front reaches the position
  double time_to_enter_s = 0;  // 0 when in the path now
  double ttc_s = 0;            // when the front reaches the person while in the path
  double distance_m = 0;       // the vehicle's travel to that contact, v ttc_s
  AlertLevel level = AlertLevel::kNone;
};

struct CollisionAssessment {
  std::vector<TrackAssessment> tracks;   // the confirmed tracks, in input order
  AlertLevel level = AlertLevel::kNone;  // the highest of the tracks'
  int track_id = -1;                     // the track that set it (earliest contact), -1: none
  double intervention_distance_m = 0;    // d_req of this frame
  double warning_distance_m = 0;
};

// Assesses the tracks against the path of a vehicle moving at `motion` (config validated).
CollisionAssessment AssessCollisions(const VehicleMotion& motion, const VehicleGeometry& geometry,
                                     const SafetyConfig& config,
                                     const std::vector<VehicleTrack>& tracks);

}  // namespace tofir::detector
