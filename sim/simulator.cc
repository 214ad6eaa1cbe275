#include "sim/simulator.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "sim/proximity.h"

namespace tofir::sim {
namespace {

core::Transform BodyTransform(const mjData* d, int body) {
  core::Transform X = core::Transform::Identity();
  X.translation() = core::Vec3(d->xpos[3 * body], d->xpos[3 * body + 1], d->xpos[3 * body + 2]);
  const mjtNum* q = d->xquat + 4 * body;
  X.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  return X;
}

// Reads a shared track; keeps it alive.
class TrackSource : public scenes::PoseSource {
 public:
  explicit TrackSource(std::shared_ptr<const PoseTrack> track) : track_(std::move(track)) {}
  scenes::WorldPose PoseAt(double time_s) const override { return track_->PoseAt(time_s); }

 private:
  std::shared_ptr<const PoseTrack> track_;
};

std::vector<std::size_t> PartsPerActor(const scenes::World& world) {
  std::vector<std::size_t> parts;
  for (const scenes::Actor& a : world.actors) parts.push_back(a.parts.size());
  return parts;
}

}  // namespace

Simulator::Simulator(const scenes::World& world, const core::Scenario& scenario,
                     const SimOptions& options)
    : world_(world),
      scenario_(scenario),
      model_(BuildSimModel(world, scenario, SimModelOptions{options.timestep_s})),
      data_(MakeData(model_.model.get())),
      people_(world, scenario),
      track_(std::make_shared<PoseTrack>(PartsPerActor(world))),
      dt_(options.timestep_s) {
  if (!(dt_ > 0)) throw core::Error("simulation timestep must be > 0");
  mjData* d = data_.get();
  if (model_.chassis_body >= 0) {
    const core::VehicleConfig& vc = *scenario_.vehicle;
    controller_ = std::make_unique<DriverController>(vc);
    // Torques that give the configured accelerations to the whole vehicle, wheels spinning up
    // or down with it: a (m r + n I / r) shared by n wheels.
    const double n = static_cast<double>(model_.wheel_dof.size());
    const double r = model_.vehicle.wheel_radius_m;
    const double per_accel = (model_.mass_kg * r + n * model_.wheel_inertia_kgm2 / r) / n;
    brake_torque_nm_ = vc.brake_decel_mps2 * per_accel;
    drive_torque_nm_ = vc.drive_accel_mps2 * per_accel;
    // Start at the target speed in the direction of travel, wheels rolling.
    const double v0 = TargetSpeed(vc, 0);
    const double heading = core::DegToRad(vc.heading_deg);
    const double sign = vc.travel_sign();
    d->qvel[model_.chassis_dof + 0] = sign * v0 * std::cos(heading);
    d->qvel[model_.chassis_dof + 1] = sign * v0 * std::sin(heading);
    for (int dof : model_.wheel_dof) d->qvel[dof] = sign * v0 / r;
    state_.speed_mps = v0;
  }
  for (std::size_t a = 0; a < world.actors.size(); ++a) {
    proximity_of_actor_.push_back(-1);
    if (world.actors[a].kind != scenes::ActorKind::kPerson) continue;
    proximity_of_actor_.back() = static_cast<int>(proximity_.size());
    PersonProximity p;
    p.person = world.actors[a].name;
    p.actor = static_cast<int>(a);
    p.min_distance_m = std::numeric_limits<double>::infinity();
    proximity_.push_back(p);
  }
  in_contact_.assign(world.actors.size(), false);
}

Simulator::~Simulator() = default;

void Simulator::SetController(std::unique_ptr<VehicleController> controller) {
  TOFIR_CHECK(controller != nullptr);
  controller_ = std::move(controller);
}

VehicleController& Simulator::controller() {
  if (!controller_) {
    throw core::Error("scenario '" + scenario_.name +
                      "' has no vehicle: the simulator has no vehicle controller");
  }
  return *controller_;
}

void Simulator::RaiseAlert(AlertLevel level, double time_s) {
  if (controller_) controller_->OnAlert(level, time_s);
}

std::unique_ptr<scenes::PoseSource> Simulator::MakePoseSource() const {
  return std::make_unique<TrackSource>(track_);
}

void Simulator::AdvanceTo(double time_s) {
  while (track_->size() == 0 || track_->end_s() < time_s - 1e-9) Step();
}

scenes::WorldPose Simulator::CurrentPose(double t, const scenes::WorldPose& scripted) const {
  scenes::WorldPose pose = scripted;
  pose.time_s = t;
  if (model_.chassis_body < 0) return pose;
  const mjData* d = data_.get();
  pose.X_WV = BodyTransform(d, model_.chassis_body);
  const int va = world_.vehicle_actor;
  pose.X_WA[va] = pose.X_WV;
  const scenes::VehicleModel& vm = model_.vehicle;
  for (std::size_t p = 0; p < vm.parts.size(); ++p) pose.X_WP[va][p] = pose.X_WV * vm.X_VP[p];
  for (std::size_t w = 0; w < vm.wheels.size(); ++w) {
    pose.X_WP[va][vm.wheels[w]] = BodyTransform(d, model_.wheel_body[w]);
  }
  return pose;
}

void Simulator::DetectCollisions(double t) {
  const mjData* d = data_.get();
  std::vector<bool> touching(world_.actors.size(), false);
  std::vector<int> contact_of(world_.actors.size(), -1);
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    if (con.dist >= 0) continue;
    const int g1 = con.geom1, g2 = con.geom2;
    int person = -1;
    if (model_.geom_person_actor[g1] >= 0 && model_.geom_vehicle[g2]) {
      person = model_.geom_person_actor[g1];
    } else if (model_.geom_person_actor[g2] >= 0 && model_.geom_vehicle[g1]) {
      person = model_.geom_person_actor[g2];
    }
    if (person < 0) continue;
    touching[person] = true;
    if (contact_of[person] < 0) contact_of[person] = c;
  }
  for (std::size_t a = 0; a < touching.size(); ++a) {
    if (touching[a] && !in_contact_[a]) {
      const mjContact& con = d->contact[contact_of[a]];
      CollisionEvent e;
      e.time_s = t;
      e.person = world_.actors[a].name;
      e.actor = static_cast<int>(a);
      e.vehicle_speed_mps = state_.speed_mps;
      e.position_m = core::Vec3(con.pos[0], con.pos[1], con.pos[2]);
      collisions_.push_back(e);
    }
    in_contact_[a] = touching[a];
  }
}

void Simulator::UpdateProximity(const scenes::WorldPose& pose, double t) {
  if (model_.chassis_body < 0) return;
  std::vector<core::Transform> X_WB;
  for (const ProxyBox& b : model_.vehicle_boxes) X_WB.push_back(pose.X_WV * b.X_BB);
  const bool stops_now = braking_.stopped() && braking_.stop_s == t;
  for (PersonProximity& prox : proximity_) {
    const double best = PersonDistance(prox.actor, pose, X_WB, prox.min_distance_m);
    if (best < prox.min_distance_m) {
      prox.min_distance_m = best;
      prox.time_of_min_s = t;
    }
    if (stops_now) {
      prox.distance_at_stop_m =
          PersonDistance(prox.actor, pose, X_WB, std::numeric_limits<double>::infinity());
    }
  }
}

double Simulator::PersonDistance(int a, const scenes::WorldPose& pose,
                                 const std::vector<core::Transform>& X_WB, double bound) const {
  double best = bound;
  for (std::size_t p = 0; p < model_.part_capsule[a].size(); ++p) {
    const ProxyCapsule& c = model_.part_capsule[a][p];
    const core::Vec3 a_W = pose.X_WP[a][p] * c.p0, b_W = pose.X_WP[a][p] * c.p1;
    const core::Vec3 centre = 0.5 * (a_W + b_W);
    const double reach = 0.5 * (b_W - a_W).norm() + c.radius_m;
    for (std::size_t k = 0; k < X_WB.size(); ++k) {
      const core::Vec3& size = model_.vehicle_boxes[k].size_m;
      // A lower bound first: the centre's distance less the capsule's reach.
      if (PointBoxDistance(centre, X_WB[k], size) - reach >= best) continue;
      best = std::min(best, CapsuleBoxDistance(a_W, b_W, c.radius_m, X_WB[k], size));
    }
  }
  return best;
}

void Simulator::Step() {
  const mjModel* m = model_.model.get();
  mjData* d = data_.get();
  const double t = static_cast<double>(steps_) * dt_;
  d->time = t;

  // People for time t.
  const scenes::WorldPose scripted = people_.PoseAt(t);
  SetMocapPoses(model_, scripted, d);

  // The vehicle's state at t from qpos / qvel (mj_step1 only computes positions from them), and
  // the commands for it, before mj_step1: it builds the constraint rows, brake friction included.
  // Speeds and the drive's torque are along the direction of travel (reversing: -x).
  if (model_.chassis_body >= 0) {
    const core::VehicleConfig& vc = *scenario_.vehicle;
    const mjtNum* q = d->qpos + model_.chassis_qpos + 3;
    const core::Vec3 x_axis =
        Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix().col(0);
    const core::Vec3 v(d->qvel[model_.chassis_dof], d->qvel[model_.chassis_dof + 1],
                       d->qvel[model_.chassis_dof + 2]);
    if (steps_ > 0) state_.distance_m += state_.speed_mps * dt_;
    state_.speed_mps = vc.travel_sign() * v.dot(x_axis);
    state_.time_s = t;

    if (vc.brake_alert_s && !scripted_alert_sent_ && t >= *vc.brake_alert_s) {
      controller_->OnAlert(AlertLevel::kIntervention, *vc.brake_alert_s);
      scripted_alert_sent_ = true;
    }
    const VehicleCommand command = controller_->Command(state_);
    if (!braking_.braking() && t >= controller_->brake_start_s()) {
      braking_.brake_start_s = t;
      braking_.speed_at_brake_mps = state_.speed_mps;
      braking_.distance_at_brake_m = state_.distance_m;
    }
    if (braking_.braking() && !braking_.stopped() &&
        state_.speed_mps <= BrakingRecord::kStoppedSpeed_mps) {
      braking_.stop_s = t;
      braking_.stopping_distance_m = state_.distance_m - braking_.distance_at_brake_m;
    }
    const double throttle = std::clamp(command.throttle, 0.0, 1.0);
    const double brake = std::clamp(command.brake, 0.0, 1.0);
    for (int dof : model_.wheel_dof) {
      d->qfrc_applied[dof] = vc.travel_sign() * throttle * drive_torque_nm_;
      model_.model->dof_frictionloss[dof] = brake * brake_torque_nm_;
    }
  }

  mj_step1(m, d);
  const scenes::WorldPose pose = CurrentPose(t, scripted);
  track_->Record(pose);
  DetectCollisions(t);
  UpdateProximity(pose, t);

  mj_step2(m, d);
  ++steps_;
}

}  // namespace tofir::sim
