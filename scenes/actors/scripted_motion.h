// Kinematic motion straight from the scenario (the PoseSource behind MakeScriptedMotion):
//
// - A person walks the polyline start_m -> waypoints_m[0] -> ... (z ignored: feet on the floor,
//   z = 0) at speed_mps, starting at start_time_s. While moving the pose is `walking`, the body
//   faces along the current segment, and the gait phase is distance walked / stride length
//   (StrideLength, 0.83 x height). Before starting, after arriving, or without waypoints the
//   person has the configured pose and faces heading_deg.
// - Pose events (people[].events) change this from their time on: an event with pose `walking`
//   lets the person walk on along the path, any other pose stops them where they are, in that
//   pose, facing the way they walked (walk, stop, crouch, walk on). The distance walked counts
//   only the walking time, and the gait phase follows it.
// - The vehicle starts at start_m (z ignored) and drives along heading_deg at speed_mps from
//   t = 0 (no braking: that is sim/'s closed loop); its wheels turn with the distance driven.
//
// WorldPose::X_WA[actor] is the actor's body
// frame in the world, X_WP[actor][part] = X_WA * X_body_part, and X_WV the vehicle's body frame.
#pragma once

#include <vector>

#include "core/math.h"
#include "core/scenario.h"
#include "scenes/actors/person.h"
#include "scenes/actors/vehicle.h"
#include "scenes/world/world.h"

namespace tofir::scenes {

class ScriptedMotion : public PoseSource {
 public:
  ScriptedMotion(const World& world, const core::Scenario& scenario);

  WorldPose PoseAt(double time_s) const override;

  struct PersonState {
    core::Transform X_WB = core::Transform::Identity();  // body frame (feet on z = 0)
    PersonPose pose = PersonPose::kStanding;
    double gait_phase = 0;  // in [0, 1)
    double distance_m = 0;  // walked so far along the path
    bool moving = false;
  };
  // The state of scenario.people[person] at a time.
  PersonState PersonAt(int person, double time_s) const;
  // The vehicle body frame in the world at a time (identity without a vehicle).
  core::Transform VehicleAt(double time_s) const;

 private:
  struct Walker {
    PersonSpec spec;
    PersonPose configured = PersonPose::kStanding;
    std::vector<double> event_times_s;    // increasing
    std::vector<PersonPose> event_poses;  // pose from each event on
    std::vector<core::Vec2> points;       // start, then waypoints (x, y)
    std::vector<double> cumulative;       // path length at each point
    double speed_mps = 0, start_time_s = 0, heading_rad = 0;
  };

  // What PoseAt needs of each actor of the World (copied, so the World may go away).
  struct ActorSlot {
    int person = -1;  // index into walkers_, or -1
    bool vehicle = false;
    std::size_t parts = 0;
  };
  // Seconds spent walking between start_time_s and time_s (events can stop the walk).
  static double WalkingTime(const Walker& w, double time_s);

  std::vector<ActorSlot> actors_;
  std::vector<Walker> walkers_;  // one per scenario person
  bool has_vehicle_ = false;
  core::Vec2 vehicle_start_ = core::Vec2::Zero();
  double vehicle_heading_rad_ = 0;
  double vehicle_velocity_mps_ = 0;  // along the vehicle's x: negative when reversing
  VehicleModel vehicle_model_;
};

}  // namespace tofir::scenes
