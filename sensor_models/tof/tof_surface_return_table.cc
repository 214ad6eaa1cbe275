#include "sensor_models/tof/tof_surface_return_table.h"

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
  nodes_.resize(n + 1);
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
    Node& node = nodes_[i];
    node.t = std::exp(-alpha * r);
    node.t_slope = -alpha * node.t;
    node.g = h * node.t * node.t / (r0 * r0);
    node.g_slope = node.g * (dlog_h / r0 - 2 * alpha);
    node.phase = std::polar(1.0, k * r);
    node.phase_slope = std::complex<double>(0, k) * node.phase;
  }
}

SurfaceReturn SurfaceReturnTable::At(const HermiteWeights& w) const {
  const Node &a = nodes_[w.i], &b = nodes_[w.i + 1];
  SurfaceReturn s;
  s.g = w.h00 * a.g + w.h10 * a.g_slope + w.h01 * b.g + w.h11 * b.g_slope;
  s.t = w.h00 * a.t + w.h10 * a.t_slope + w.h01 * b.t + w.h11 * b.t_slope;
  s.phase = w.h00 * a.phase + w.h10 * a.phase_slope + w.h01 * b.phase + w.h11 * b.phase_slope;
  return s;
}

}  // namespace tofir::sensors
