// The recorded motion of a simulation: the pose of every rigid part of every actor at each step,
// answered for any time by interpolation (docs/architecture.md: the sensors render from it).
// Between two recorded steps positions are interpolated linearly and rotations by slerp, so a
// ToF bucket a few milliseconds long sees the motion of the simulation, not of a script.
#pragma once

#include <cstddef>
#include <vector>

#include "core/math.h"
#include "scenes/world/world.h"

namespace tofir::sim {

class PoseTrack : public scenes::PoseSource {
 public:
  // `parts_per_actor[a]`: the number of parts of world actor a (every recorded pose has them).
  explicit PoseTrack(std::vector<std::size_t> parts_per_actor);

  // Appends a step; times must increase. core::Error when the layout does not match.
  void Record(const scenes::WorldPose& pose);

  // Interpolated pose; before the first step the first, after the last the last (the caller that
  // renders must have simulated that far: Simulator::AdvanceTo). core::Error when empty.
  scenes::WorldPose PoseAt(double time_s) const override;

  std::size_t size() const { return times_.size(); }
  double time_s(std::size_t step) const { return times_[step]; }
  double begin_s() const { return times_.empty() ? 0 : times_.front(); }
  double end_s() const { return times_.empty() ? 0 : times_.back(); }
  scenes::WorldPose Step(std::size_t step) const { return Interpolate(step, step, 0); }
  // The bytes one recorded step holds (a run checks its track against core::kMaxPoseTrackBytes
  // before simulating).
  std::size_t bytes_per_step() const { return per_step_ * sizeof(Rigid) + sizeof(double); }
  // Rigid transforms per step: every actor part, every actor, the vehicle.
  std::size_t poses_per_step() const { return per_step_; }

 private:
  // One rigid transform as position + unit quaternion.
  struct Rigid {
    core::Vec3 p;
    Eigen::Quaterniond q;
  };
  scenes::WorldPose Interpolate(std::size_t i, std::size_t j, double f) const;
  static Rigid ToRigid(const core::Transform& X);
  static core::Transform Blend(const Rigid& a, const Rigid& b, double f);

  std::vector<std::size_t> parts_per_actor_;
  std::size_t per_step_ = 0;   // rigid transforms per step: parts, actors, vehicle
  std::vector<double> times_;  // per step, s
  std::vector<Rigid> rigid_;   // per step: every X_WP, then every X_WA, then X_WV
};

}  // namespace tofir::sim
