// The vehicle's odometry sensor (docs/closed_loop.md "Ego-motion"): wheel speed and yaw rate
// of the simulated vehicle as its encoders and gyro would report them, with a scale error on
// the speed (tyre radius, slip), a constant gyro bias, and white noise on both:
//   v_meas = (1 + speed_scale_error) v + N(0, speed_noise_mps²)
//   ω_meas = ω + yaw_rate_bias_rps + N(0, yaw_rate_noise_rps²)
// v and ω are the vehicle body's forward speed and yaw rate from the PoseTrack, by central
// differences over ±half a sample period. The noise is keyed by (seed, sample index).
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "core/config_schema.h"
#include "sim/pose_track.h"

namespace tofir::sim {

// The scenario's detector.odometry section (core/config_schema.h). Defaults: a wheel encoder
// on a tyre whose rolling radius is 1 % off (load, wear) and a MEMS gyro with a residual bias
// of 0.03 °/s (0.0005 rad/s) and 0.1 °/s (0.002 rad/s) of noise per sample.
struct OdometryConfig {
  double rate_hz = 100;
  double speed_noise_mps = 0.02;
  double speed_scale_error = 0.01;
  double yaw_rate_noise_rps = 0.002;
  double yaw_rate_bias_rps = 0.0005;
  core::Location where;

  template <class V>
  void Visit(V* v) {
    v->Number("rate_hz", &rate_hz, "Hz", core::Range::Closed(1, 1000), "odometry sample rate");
    v->Number("speed_noise_mps", &speed_noise_mps, "m/s", core::Range::Closed(0, 1),
              "white noise on each wheel-speed sample (1 σ)");
    v->Number("speed_scale_error", &speed_scale_error, "—", core::Range::Closed(-0.2, 0.2),
              "relative error of the measured speed (rolling radius, slip)");
    v->Number("yaw_rate_noise_rps", &yaw_rate_noise_rps, "rad/s", core::Range::Closed(0, 1),
              "white noise on each yaw-rate sample (1 σ)");
    v->Number("yaw_rate_bias_rps", &yaw_rate_bias_rps, "rad/s", core::Range::Closed(-0.1, 0.1),
              "constant gyro bias");
  }
  std::optional<core::ConfigProblem> CrossKeyProblem() const { return std::nullopt; }
};

struct OdometrySample {
  double time_s = 0;
  double speed_mps = 0;
  double yaw_rate_rps = 0;
};

// The heading of a body frame about the world's z (rad): atan2 of its x axis' y and x.
double Yaw(const core::Transform& X);

class Odometer {
 public:
  Odometer(OdometryConfig config, uint64_t seed) : config_(config), seed_(seed) {}
  // The samples after the previous call's last one up to time_s (inclusive), while the track
  // covers them (a sample needs the track half a period beyond it).
  std::vector<OdometrySample> SamplesUntil(const PoseTrack& track, double time_s);
  const OdometryConfig& config() const { return config_; }

 private:
  OdometryConfig config_;
  uint64_t seed_;
  int64_t next_ = 0;
};

}  // namespace tofir::sim
