#include "sensor_models/tof_surface_return_table.h"

#include <algorithm>
#include <cmath>

namespace tofir::sensors {

SurfaceReturn SurfaceReturnTable::Exact(double r, double alpha, double k, double r0) {
  SurfaceReturn s;
  s.t = std::exp(-alpha * r);
  s.g = NearFieldOverlap(r, r0) * s.t * s.t / (r * r);
  s.phase = std::polar(1.0, k * r);
  return s;
}

SurfaceReturnTable::SurfaceReturnTable(const ParticipatingMedium& medium, double max_range_m,
                                       double k, double r0) {
  if (!medium.homogeneous() || !(max_range_m > 0) || !std::isfinite(max_range_m) || !(r0 > 0)) {
    return;
  }
  const double alpha = medium.homogeneous_coefficients().alpha_nir_per_m;
  const int n = std::max(2, static_cast<int>(std::ceil(max_range_m / (r0 / 20))));
  max_range_m_ = max_range_m;
  step_m_ = max_range_m / n;
  g_.resize(n + 1);
  g_slope_.resize(n + 1);
  t_.resize(n + 1);
  t_slope_.resize(n + 1);
  phase_.resize(n + 1);
  phase_slope_.resize(n + 1);
  for (int i = 0; i <= n; ++i) {
    const double r = i == n ? max_range_m : i * step_m_;
    // g = h(x) e^{-2 alpha r} / r0^2 with x = r / r0 and h(x) = ((1 - e^{-x}) / x)^2, so
    // g' = g (h'(x) / (h(x) r0) - 2 alpha), h'/h = 2 (e^{-x} / (1 - e^{-x}) - 1 / x); at the lens
    // h = 1 and h' = -1.
    const double x = r / r0;
    double h, dlog_h;
    if (x < 1e-6) {
      h = 1 - x;
      dlog_h = -1;
    } else {
      const double e = std::exp(-x), one_minus = -std::expm1(-x);
      h = (one_minus / x) * (one_minus / x);
      dlog_h = 2 * (e / one_minus - 1 / x);
    }
    t_[i] = std::exp(-alpha * r);
    t_slope_[i] = -alpha * t_[i];
    g_[i] = h * t_[i] * t_[i] / (r0 * r0);
    g_slope_[i] = g_[i] * (dlog_h / r0 - 2 * alpha);
    phase_[i] = std::polar(1.0, k * r);
    phase_slope_[i] = std::complex<double>(0, k) * phase_[i];
  }
}

SurfaceReturn SurfaceReturnTable::At(double range_m) const {
  const double x = std::clamp(range_m, 0.0, max_range_m_) / step_m_;
  const int last = static_cast<int>(g_.size()) - 2;
  const int i = std::min(static_cast<int>(x), last);
  const double t = x - i, h = step_m_;
  const double t2 = t * t, t3 = t2 * t;
  const double h00 = 2 * t3 - 3 * t2 + 1, h10 = (t3 - 2 * t2 + t) * h, h01 = -2 * t3 + 3 * t2,
               h11 = (t3 - t2) * h;
  SurfaceReturn s;
  s.g = h00 * g_[i] + h10 * g_slope_[i] + h01 * g_[i + 1] + h11 * g_slope_[i + 1];
  s.t = h00 * t_[i] + h10 * t_slope_[i] + h01 * t_[i + 1] + h11 * t_slope_[i + 1];
  s.phase =
      h00 * phase_[i] + h10 * phase_slope_[i] + h01 * phase_[i + 1] + h11 * phase_slope_[i + 1];
  return s;
}

}  // namespace tofir::sensors
