// The odometry sensor on a recorded straight drive: the mean measured speed is (1 + scale
// error) v, the mean yaw rate the gyro bias, and the noise has the configured spread.
#include "sim/odometry.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tofir::sim {
namespace {

TEST(Odometer, ScaleErrorBiasAndNoiseOfAStraightDrive) {
  // A vehicle at 3 m/s along x for 20 s, recorded every 2 ms (no actors).
  PoseTrack track({});
  for (int k = 0; k <= 10000; ++k) {
    scenes::WorldPose pose;
    pose.time_s = 0.002 * k;
    pose.X_WV.translation() = core::Vec3(3.0 * pose.time_s, 0, 0);
    track.Record(pose);
  }
  OdometryConfig config;
  Odometer odometer(config, 3);
  const std::vector<OdometrySample> first = odometer.SamplesUntil(track, 5.0);
  const std::vector<OdometrySample> rest = odometer.SamplesUntil(track, 100.0);
  ASSERT_EQ(first.size(), 501u);  // t = 0, 0.01, ..., 5.0
  EXPECT_NEAR(rest.front().time_s, 5.01, 1e-12);
  std::vector<OdometrySample> all = first;
  all.insert(all.end(), rest.begin(), rest.end());
  double v = 0, w = 0, v2 = 0, w2 = 0;
  for (const OdometrySample& s : all) v += s.speed_mps, w += s.yaw_rate_rps;
  const double n = static_cast<double>(all.size());
  v /= n, w /= n;
  for (const OdometrySample& s : all) {
    v2 += (s.speed_mps - v) * (s.speed_mps - v);
    w2 += (s.yaw_rate_rps - w) * (s.yaw_rate_rps - w);
  }
  // Means within 4 standard errors, spreads within 10 % (n ≈ 2000).
  EXPECT_NEAR(v, 3.0 * (1 + config.speed_scale_error), 4 * config.speed_noise_mps / std::sqrt(n));
  EXPECT_NEAR(w, config.yaw_rate_bias_rps, 4 * config.yaw_rate_noise_rps / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(v2 / (n - 1)), config.speed_noise_mps, 0.1 * config.speed_noise_mps);
  EXPECT_NEAR(std::sqrt(w2 / (n - 1)), config.yaw_rate_noise_rps, 0.1 * config.yaw_rate_noise_rps);
}

}  // namespace
}  // namespace tofir::sim
