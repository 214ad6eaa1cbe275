// The simulation of a scenario (docs/architecture.md, "Data flow" step 1): MuJoCo steps the
// vehicle (drive, brakes, tyre friction) while people follow the scenario kinematically (mocap
// bodies posed by scenes::ScriptedMotion: waypoints, speed, gait, pose events). Every step is
// recorded in a PoseTrack, which the sensors render from, and checked for vehicle-person
// contacts (collision events) and each person's distance to the vehicle.
//
// Stepping: at step n (t = n dt) people are posed for t, the controller's command for the
// vehicle's state at t is applied (drive torque on every wheel, brake torque as wheel-joint dry
// friction), mj_step1 computes kinematics, contacts and constraints (the brakes' among them),
// the pose at t is recorded and checked for contacts, and mj_step2 integrates to t + dt: a
// command acts from the step at whose start it was given. Limits: the drive gives at most
// vehicle.drive_accel_mps2 and the brakes vehicle.brake_decel_mps2 (torques sized for the vehicle's
// mass and wheel inertia); the tyres slide beyond friction * g, so braking decelerates at
// min(brake_decel_mps2, friction g).
#pragma once

#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "core/math.h"
#include "core/scenario.h"
#include "scenes/actors/scripted_motion.h"
#include "scenes/world/world.h"
#include "sim/pose_track.h"
#include "sim/sim_model.h"
#include "sim/vehicle_controller.h"

namespace tofir::sim {

// A vehicle-person contact that began at time_s (one event per contact episode).
struct CollisionEvent {
  double time_s = 0;
  std::string person;
  int actor = -1;                              // world actor index
  double vehicle_speed_mps = 0;                // speed (along the travel) at the first contact
  core::Vec3 position_m = core::Vec3::Zero();  // a contact point, world frame
};

// The closest a person came to the vehicle (capsules to the vehicle's part boxes).
struct PersonProximity {
  std::string person;
  int actor = -1;
  double min_distance_m = 0;
  double time_of_min_s = 0;
  // The distance when the vehicle came to a stop (BrakingRecord::stop_s); infinite while it
  // has not stopped.
  double distance_at_stop_m = std::numeric_limits<double>::infinity();
};

// The vehicle's braking to a stop (an intervention alert, scripted or raised): when the brakes
// first acted (the first step at or after the controller's brake_start_s), the speed and
// distance driven then, and when and how far on the vehicle stopped (speed along the travel at most
// kStoppedSpeed_mps). Times are infinite while it has not happened.
struct BrakingRecord {
  static constexpr double kStoppedSpeed_mps = 0.01;
  double brake_start_s = std::numeric_limits<double>::infinity();
  double speed_at_brake_mps = 0;
  double distance_at_brake_m = 0;  // VehicleState::distance_m when braking began
  double stop_s = std::numeric_limits<double>::infinity();
  double stopping_distance_m = 0;  // from brake_start_s to stop_s (0 until stopped)
  bool braking() const { return brake_start_s < std::numeric_limits<double>::infinity(); }
  bool stopped() const { return stop_s < std::numeric_limits<double>::infinity(); }
};

struct SimOptions {
  double timestep_s = 0.002;
};

class Simulator {
 public:
  // The world must be the one BuildWorld made from the scenario.
  Simulator(const scenes::World& world, const core::Scenario& scenario,
            const SimOptions& options = {});
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  // Replaces the default DriverController (the closed-loop hook).
  void SetController(std::unique_ptr<VehicleController> controller);
  // The controller; throws core::Error when there is none (a scenario without a vehicle has no
  // DriverController, unless SetController gave one).
  VehicleController& controller();
  bool has_controller() const { return controller_ != nullptr; }
  // Forwards an alert to the controller; a no-op without one (nothing to alert).
  void RaiseAlert(AlertLevel level, double time_s);

  // Steps until the track holds a pose at or after time_s.
  void AdvanceTo(double time_s);
  void Step();

  double time_s() const { return steps_ * dt_; }  // of the next step
  int64_t steps() const { return steps_; }
  double timestep_s() const { return dt_; }
  const PoseTrack& track() const { return *track_; }
  // A PoseSource reading this simulator's track (for eval::ScenarioSession::SetPoseSource); it
  // stays valid after the simulator is gone.
  std::unique_ptr<scenes::PoseSource> MakePoseSource() const;

  const std::vector<CollisionEvent>& collisions() const { return collisions_; }
  const std::vector<PersonProximity>& proximity() const { return proximity_; }
  VehicleState vehicle_state() const { return state_; }
  const BrakingRecord& braking() const { return braking_; }
  const SimModel& model() const { return model_; }
  const mjData* data() const { return data_.get(); }

  double brake_torque_per_wheel_nm() const { return brake_torque_nm_; }
  double drive_torque_per_wheel_nm() const { return drive_torque_nm_; }

 private:
  scenes::WorldPose CurrentPose(double t, const scenes::WorldPose& scripted) const;
  void DetectCollisions(double t);
  void UpdateProximity(const scenes::WorldPose& pose, double t);
  // The distance of world actor a's capsules to the vehicle's boxes X_WB, or `bound` when it
  // is not below bound.
  double PersonDistance(int a, const scenes::WorldPose& pose,
                        const std::vector<core::Transform>& X_WB, double bound) const;

  const scenes::World& world_;
  core::Scenario scenario_;
  SimModel model_;
  DataPtr data_;
  scenes::ScriptedMotion people_;
  std::shared_ptr<PoseTrack> track_;
  std::unique_ptr<VehicleController> controller_;
  double dt_;
  int64_t steps_ = 0;
  VehicleState state_;
  BrakingRecord braking_;
  double brake_torque_nm_ = 0, drive_torque_nm_ = 0;
  bool scripted_alert_sent_ = false;
  std::vector<bool> in_contact_;  // per actor
  std::vector<CollisionEvent> collisions_;
  std::vector<PersonProximity> proximity_;  // one per person, in actor order
  std::vector<int> proximity_of_actor_;     // actor -> index in proximity_, or -1
};

}  // namespace tofir::sim
