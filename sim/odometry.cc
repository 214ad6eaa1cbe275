#include "sim/odometry.h"

#include <cmath>

#include "core/rng.h"

namespace tofir::sim {
namespace {

// The wrapped difference b - a of two angles, in (-pi, pi].
double AngleDifference(double a, double b) { return std::remainder(b - a, 2 * M_PI); }

}  // namespace

double Yaw(const core::Transform& X) { return std::atan2(X.linear()(1, 0), X.linear()(0, 0)); }

std::vector<OdometrySample> Odometer::SamplesUntil(const PoseTrack& track, double time_s) {
  std::vector<OdometrySample> samples;
  const double period = 1.0 / config_.rate_hz, half = 0.5 * period;
  for (;; ++next_) {
    const double t = static_cast<double>(next_) * period;
    if (t > time_s || t + half > track.end_s() || track.size() == 0) break;
    const core::Transform a = track.PoseAt(std::max(t - half, track.begin_s())).X_WV;
    const core::Transform b = track.PoseAt(t + half).X_WV;
    const double dt = t + half - std::max(t - half, track.begin_s());
    // The body's forward speed: the displacement along the mean heading.
    const double heading = Yaw(a) + 0.5 * AngleDifference(Yaw(a), Yaw(b));
    const core::Vec3 d = b.translation() - a.translation();
    const double v = (d.x() * std::cos(heading) + d.y() * std::sin(heading)) / dt;
    const double w = AngleDifference(Yaw(a), Yaw(b)) / dt;
    double n_v = 0, n_w = 0;
    core::NormalPairAt(core::HashKey({seed_, static_cast<uint64_t>(core::Stream::kOdometry),
                                      static_cast<uint64_t>(next_)}),
                       &n_v, &n_w);
    samples.push_back({t, (1 + config_.speed_scale_error) * v + config_.speed_noise_mps * n_v,
                       w + config_.yaw_rate_bias_rps + config_.yaw_rate_noise_rps * n_w});
  }
  return samples;
}

}  // namespace tofir::sim
