// The person tracker of the closed loop (docs/closed_loop.md, "Tracking"): people in the ground
// plane of a fixed odometry frame (x, y in m; the loop moves each GroundDetection there with the
// vehicle's dead-reckoned pose before the update). Global nearest neighbour tracking (Blackman &
// Popoli, "Design and Analysis of Modern Tracking Systems", Artech House 1999, ch. 6-7):
//   predict    each track by the constant-velocity filter (detector/tracking/constant_velocity.h)
//              to the update time;
//   gate       track-detection pairs with d² = r' S^-1 r <= the chi-square (2 dof) quantile of
//              gate_probability, -2 ln(1 - p) (9.21 at p = 0.99);
//   assign     optimally (detector/tracking/assignment.h) on d² + ln det S: twice the negative
//              log-likelihood of the innovation up to a constant, so an uncertain (coasting)
//              track, whose large S makes every d² small, pays for its uncertainty and does not
//              take detections from a well-predicted one; confirmed tracks first, tentative ones
//              on the detections left (as DeepSORT's matching cascade): otherwise a detection in
//              the 1 - p tail of a confirmed track's gate starts a tentative track right there,
//              which is cheaper for the next detection, and the person's id changes;
//   correct    assigned tracks (Kalman update); the others coast on their prediction;
//   confirm    a tentative track with confirm_hits hits among its last confirm_window updates;
//   delete     a tentative track at tentative_max_misses consecutive misses (by default as soon
//              as M of N can no longer be met with any hit it has), a confirmed one at
//              confirmed_max_misses;
//   birth      a tentative track from each unassigned detection: position and covariance of the
//              detection, velocity 0 with covariance (v_max² / gate) I, so that a person who
//              walks off at up to max_walking_speed_mps is inside the gate at the next update.
// Ids are consecutive integers from 0 in order of birth, births in the order of the detections;
// tracks are kept in id order. Every step is deterministic.
//
// | parameter             | units  | default | range                  | meaning                   |
// |-----------------------|--------|---------|------------------------|---------------------------|
// | accel_psd_m2ps3       | m²/s³  | 1.0     | (0, 100]               | white acceleration PSD q  |
// | gate_probability      | -      | 0.99    | (0, 1)                 | chi-square gate (2 dof)   |
// | max_walking_speed_mps | m/s    | 2.5     | (0, 15]                | sets the birth velocity σ |
// | confirm_hits          | -      | 3       | [1, confirm_window]    | M of M-of-N confirmation  |
// | confirm_window        | -      | 5       | [1, 32]                | N, in updates             |
// | tentative_max_misses  | -      | 3       | [1, N - M + 1]         | deletes a tentative track |
// | confirmed_max_misses  | -      | 5       | [1, 1000]              | deletes a confirmed track |
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/config_schema.h"
#include "detector/detection.h"

namespace tofir::detector {

// The scenario's detector.tracker section (core/config_schema.h).
struct TrackerConfig {
  double accel_psd_m2ps3 = 1.0;
  double gate_probability = 0.99;
  double max_walking_speed_mps = 2.5;
  int confirm_hits = 3;
  int confirm_window = 5;
  int tentative_max_misses = 3;
  int confirmed_max_misses = 5;
  core::Location where;

  template <class V>
  void Visit(V* v) {
    v->Number("accel_psd_m2ps3", &accel_psd_m2ps3, "m²/s³", core::Range{0, 100, true, false},
              "q: white-acceleration spectral density of the constant-velocity model");
    v->Number("gate_probability", &gate_probability, "—", core::Range::Open(0, 1),
              "chi-square gate (2 dof) on the Mahalanobis distance");
    v->Number("max_walking_speed_mps", &max_walking_speed_mps, "m/s",
              core::Range{0, 15, true, false}, "sets a new track's velocity uncertainty");
    v->Integer("confirm_hits", &confirm_hits, 1, 32, "M: hits that confirm a track ...");
    v->Integer("confirm_window", &confirm_window, 1, 32, "N: ... among its last N updates");
    v->Integer("tentative_max_misses", &tentative_max_misses, 1, 32,
               "a tentative track dies after this many misses in a row (at most N − M + 1)");
    v->Integer("confirmed_max_misses", &confirmed_max_misses, 1, 1000,
               "a confirmed track dies after this many misses in a row");
  }
  // M <= N and a tentative track's misses that still allow M of N.
  std::optional<core::ConfigProblem> CrossKeyProblem() const;
  // Throws core::Error naming tracking.<field> when a rule is broken.
  void Validate() const;
};

// The chi-square quantile of 2 degrees of freedom, -2 ln(1 - probability): the gate on d².
double ChiSquare2Quantile(double probability);

struct Track {
  int id = 0;
  Eigen::Vector4d state = Eigen::Vector4d::Zero();  // [px py vx vy]: m, m/s, odometry frame
  Eigen::Matrix4d covariance = Eigen::Matrix4d::Identity();  // of state: m², m²/s, m²/s²
  bool confirmed = false;
  int hits = 0;             // updates with an assigned detection since birth (the birth included)
  int misses = 0;           // consecutive updates without one, up to the latest
  int age = 0;              // updates since birth (1 at birth)
  double first_time_s = 0;  // time of the birth update
  double confirmed_time_s = std::numeric_limits<double>::quiet_NaN();  // NaN while tentative
  uint32_t hit_history = 0;  // bit k set: a hit k updates ago (bit 0: the latest update)
};

class PersonTracker {
 public:
  // Validates config (core::Error).
  explicit PersonTracker(const TrackerConfig& config = {});

  // One update at time_s (s, non-decreasing across calls) with the detections of that time, in
  // the odometry frame: position_m and covariance_m2 (symmetric positive definite) are used;
  // score and each detection's own time_s are not (the detector has thresholded the score, and
  // the loop stamps a frame's detections with the update time). core::Error for a time earlier than
  // the previous one, a non-finite input or a covariance that is not positive definite.
  void Update(double time_s, const std::vector<GroundDetection>& detections);

  // The live tracks after the latest update, tentative and confirmed, in id order.
  const std::vector<Track>& tracks() const { return tracks_; }
  const TrackerConfig& config() const { return config_; }

 private:
  void PredictTo(double time_s);
  Eigen::MatrixXd GatedCosts(const std::vector<GroundDetection>& detections) const;
  std::vector<int> AssignConfirmedFirst(const Eigen::MatrixXd& cost) const;
  void ApplyAssignment(const std::vector<GroundDetection>& detections,
                       const std::vector<int>& columns);
  void ConfirmAndDelete(double time_s);
  void AddBirths(double time_s, const std::vector<GroundDetection>& detections,
                 const std::vector<int>& columns);

  TrackerConfig config_;
  double gate_d2_ = 0;             // ChiSquare2Quantile(gate_probability)
  double birth_velocity_var_ = 0;  // m²/s², per axis
  std::vector<Track> tracks_;
  int next_id_ = 0;
  double time_s_ = 0;
  bool started_ = false;
};

}  // namespace tofir::detector
