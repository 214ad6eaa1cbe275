// The range factors of a ToF surface return in an empty or homogeneous medium, tabulated once per
// camera (docs/tof.md "Light per ray"): a Lambertian return at range r is
//   L = rho/pi I cos(theta_s) g(r),   g(r) = xi(r) T(r)^2 / r^2,   phasor L e^{i k r},
// and the ambient light it reflects is attenuated by T(r) = e^{-alpha r}. Nodes r0 / 20 apart
// (r0 the LED overlap distance), cubic Hermite with the exact slopes, as the backscatter table.
#pragma once

#include <complex>
#include <vector>

#include "sensor_models/media/participating_medium.h"

namespace tofir::sensors {

struct SurfaceReturn {
  double g = 0;                   // xi T^2 / r^2, 1/m^2
  std::complex<double> phase{1};  // e^{i k r}
  double t = 1;                   // one-way transmittance
};

class SurfaceReturnTable {
 public:
  SurfaceReturnTable() = default;
  // Empty (valid() false) when the medium has a local part (puffs or grids).
  SurfaceReturnTable(const ParticipatingMedium& medium, double max_range_m, double wavenumber_per_m,
                     double overlap_distance_m);

  bool valid() const { return !nodes_.empty(); }
  double max_range_m() const { return max_range_m_; }
  double step_m() const { return step_m_; }
  // The factors at range_m in (0, max_range_m] (requires valid()).
  SurfaceReturn At(double range_m) const { return At(Weights(range_m)); }
  // The same in two steps, as HomogeneousBackscatterTable (whose weights serve this table too
  // when both have the same max_range_m and step_m).
  HermiteWeights Weights(double range_m) const {
    return HermiteWeightsAt(range_m, max_range_m_, step_m_, static_cast<int>(nodes_.size()) - 1);
  }
  SurfaceReturn At(const HermiteWeights& w) const;
  // The same in closed form (what the nodes hold).
  static SurfaceReturn Exact(double range_m, double alpha_per_m, double wavenumber_per_m,
                             double overlap_distance_m);

 private:
  struct Node {
    double g, g_slope, t, t_slope;
    std::complex<double> phase, phase_slope;
  };
  double max_range_m_ = 0, step_m_ = 1;
  std::vector<Node> nodes_;
};

}  // namespace tofir::sensors
