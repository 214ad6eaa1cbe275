#include "detector/tracking/person_tracker.h"

#include <algorithm>
#include <bitset>
#include <cmath>
#include <string>

#include <Eigen/Cholesky>

#include "core/error.h"
#include "detector/tracking/assignment.h"
#include "detector/tracking/constant_velocity.h"

namespace tofir::detector {
namespace {

// Hits among the last `window` updates.
int RecentHits(const Track& track, int window) {
  const uint32_t mask = window >= 32 ? ~uint32_t{0} : (uint32_t{1} << window) - 1;
  return static_cast<int>(std::bitset<32>(track.hit_history & mask).count());
}

// Finite position, symmetric positive definite covariance.
void CheckDetection(const GroundDetection& d, size_t index) {
  const std::string which = "tracker: detection " + std::to_string(index);
  if (!d.position_m.allFinite() || !d.covariance_m2.allFinite()) {
    throw core::Error(which + " has a non-finite position or covariance");
  }
  const Eigen::Matrix2d& R = d.covariance_m2;
  // Symmetric to rounding (a rotated covariance R_V C R_V' is), then Cholesky succeeds.
  const bool symmetric = std::abs(R(0, 1) - R(1, 0)) <= 1e-9 * (R(0, 0) + R(1, 1));
  if (!symmetric || Eigen::LLT<Eigen::Matrix2d>(R).info() != Eigen::Success) {
    throw core::Error(which + " covariance is not symmetric positive definite");
  }
}

}  // namespace

std::optional<core::ConfigProblem> TrackerConfig::CrossKeyProblem() const {
  if (confirm_hits > confirm_window) {
    return core::ConfigProblem{"confirm_hits", "must be in [1, confirm_window]"};
  }
  // More consecutive misses than N - M + 1 leave no window of N with M hits: the track could
  // never be confirmed, only kept.
  if (tentative_max_misses > confirm_window - confirm_hits + 1) {
    return core::ConfigProblem{"tentative_max_misses",
                               "must be in [1, confirm_window - confirm_hits + 1]"};
  }
  return std::nullopt;
}

void TrackerConfig::Validate() const { core::ValidateConfigOrThrow(*this, "detector.tracker"); }

double ChiSquare2Quantile(double probability) { return -2 * std::log1p(-probability); }

PersonTracker::PersonTracker(const TrackerConfig& config) : config_(config) {
  config_.Validate();
  gate_d2_ = ChiSquare2Quantile(config_.gate_probability);
  // Births start at rest: a walker of speed v_max moves v_max dt, which against the velocity
  // part of the innovation covariance, dt² v_max² / gate, gives d² <= gate (R and Q only add).
  birth_velocity_var_ = config_.max_walking_speed_mps * config_.max_walking_speed_mps / gate_d2_;
}

void PersonTracker::Update(double time_s, const std::vector<GroundDetection>& detections) {
  if (!std::isfinite(time_s) || (started_ && time_s < time_s_)) {
    throw core::Error("tracker: update time " + std::to_string(time_s) +
                      " s is not finite or precedes the previous update");
  }
  for (size_t j = 0; j < detections.size(); ++j) CheckDetection(detections[j], j);

  // Predict, gate, assign, correct or coast, births, then confirm (a birth may meet M = 1)
  // and delete.
  PredictTo(time_s);
  const std::vector<int> columns = AssignConfirmedFirst(GatedCosts(detections));
  ApplyAssignment(detections, columns);
  AddBirths(time_s, detections, columns);
  ConfirmAndDelete(time_s);
  time_s_ = time_s;
  started_ = true;
}

void PersonTracker::PredictTo(double time_s) {
  if (!started_) return;
  for (Track& track : tracks_) {
    CvPredict(time_s - time_s_, config_.accel_psd_m2ps3, &track.state, &track.covariance);
  }
}

Eigen::MatrixXd PersonTracker::GatedCosts(const std::vector<GroundDetection>& detections) const {
  Eigen::MatrixXd cost(tracks_.size(), detections.size());
  for (size_t i = 0; i < tracks_.size(); ++i) {
    for (size_t j = 0; j < detections.size(); ++j) {
      const Innovation in = CvInnovation(tracks_[i].state, tracks_[i].covariance,
                                         detections[j].position_m, detections[j].covariance_m2);
      cost(i, j) = in.mahalanobis2 <= gate_d2_ ? in.mahalanobis2 + in.log_det : kForbidden;
    }
  }
  return cost;
}

std::vector<int> PersonTracker::AssignConfirmedFirst(const Eigen::MatrixXd& cost) const {
  std::vector<int> columns(tracks_.size(), -1);
  Eigen::MatrixXd open = cost;  // detections taken by the first stage become forbidden
  for (bool confirmed : {true, false}) {
    std::vector<int> rows;
    for (size_t i = 0; i < tracks_.size(); ++i) {
      if (tracks_[i].confirmed == confirmed) rows.push_back(static_cast<int>(i));
    }
    const std::vector<int> stage = SolveAssignment(open(rows, Eigen::all));
    for (size_t k = 0; k < rows.size(); ++k) {
      columns[rows[k]] = stage[k];
      if (stage[k] >= 0) open.col(stage[k]).setConstant(kForbidden);
    }
  }
  return columns;
}

void PersonTracker::ApplyAssignment(const std::vector<GroundDetection>& detections,
                                    const std::vector<int>& columns) {
  for (size_t i = 0; i < tracks_.size(); ++i) {
    Track& track = tracks_[i];
    ++track.age;
    track.hit_history <<= 1;
    if (columns[i] < 0) {
      ++track.misses;
      continue;
    }
    const GroundDetection& d = detections[columns[i]];
    const Innovation in =
        CvInnovation(track.state, track.covariance, d.position_m, d.covariance_m2);
    CvCorrect(in, d.covariance_m2, &track.state, &track.covariance);
    ++track.hits;
    track.misses = 0;
    track.hit_history |= 1;
  }
}

void PersonTracker::ConfirmAndDelete(double time_s) {
  for (Track& track : tracks_) {
    if (!track.confirmed && RecentHits(track, config_.confirm_window) >= config_.confirm_hits) {
      track.confirmed = true;
      track.confirmed_time_s = time_s;
    }
  }
  const auto dead = [&](const Track& track) {
    return track.misses >=
           (track.confirmed ? config_.confirmed_max_misses : config_.tentative_max_misses);
  };
  tracks_.erase(std::remove_if(tracks_.begin(), tracks_.end(), dead), tracks_.end());
}

void PersonTracker::AddBirths(double time_s, const std::vector<GroundDetection>& detections,
                              const std::vector<int>& columns) {
  std::vector<char> assigned(detections.size(), 0);
  for (int j : columns) {
    if (j >= 0) assigned[j] = 1;
  }
  for (size_t j = 0; j < detections.size(); ++j) {
    if (assigned[j]) continue;
    Track track;
    track.id = next_id_++;
    track.state << detections[j].position_m, 0, 0;
    track.covariance = Eigen::Matrix4d::Zero();
    track.covariance.topLeftCorner<2, 2>() = detections[j].covariance_m2;
    track.covariance.bottomRightCorner<2, 2>() = birth_velocity_var_ * Eigen::Matrix2d::Identity();
    track.hits = 1;
    track.age = 1;
    track.first_time_s = time_s;
    track.hit_history = 1;
    tracks_.push_back(track);
  }
}

}  // namespace tofir::detector
