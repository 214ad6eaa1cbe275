// Band-integrated Planck radiance for the thermal camera (docs/thermal.md):
//
//   L(T) = int_{lo}^{hi} R(lambda) 2 h c^2 / lambda^5 / (exp(h c / (lambda k T)) - 1) d lambda
//
// in W m^-2 sr^-1, over a band [lo, hi] (7.5-13 um for the A300) with an optional relative
// spectral response R(lambda) (1 when absent). Reference values (7.5-13 um, R = 1):
// L(300 K) = 51.48, L(310.15 K) = 60.36 W m^-2 sr^-1.
//
// Integration: composite 8-point Gauss-Legendre on panels of at most 1/16 um whose ends include
// every break point of the response (R is piecewise linear, so each panel is smooth): relative
// error < 1e-12 against adaptive quadrature. PlanckTable tabulates L and dL/dT on a 0.5 K grid
// and interpolates by cubic Hermite (error h^4 / 384 max|L''''| < 1e-10 relative at 300 K);
// its inverse interpolates a second table on a uniform radiance grid and polishes the result by
// Newton steps on the first (safeguarded Newton on the cubic builds that second table).
#pragma once

#include <vector>

namespace tofir::sensors {

// Physical constants (CODATA 2018, exact SI values).
constexpr double kPlanckConstant_Js = 6.62607015e-34;
constexpr double kBoltzmann_J_per_K = 1.380649e-23;

// A relative spectral response: R at increasing wavelengths, linearly interpolated between them
// and 0 outside [front, back]. Empty = flat (R = 1 over the whole band).
struct SpectralResponse {
  std::vector<double> wavelength_um;  // strictly increasing, > 0
  std::vector<double> response;       // same length, each in [0, 1]

  bool empty() const { return wavelength_um.empty(); }
  double At(double wavelength_um) const;
  // core::Error when lengths differ, wavelengths are not increasing or values leave [0, 1].
  void Validate() const;
};

// Planck's spectral radiance B(lambda, T) in W m^-2 sr^-1 um^-1.
double SpectralRadiance(double wavelength_um, double temperature_K);

// Band radiance L(T) (W m^-2 sr^-1) and its derivative dL/dT (W m^-2 sr^-1 K^-1) by composite
// Gauss-Legendre quadrature (see the header comment). T must be > 0.
struct BandRadianceResult {
  double radiance = 0;
  double derivative = 0;
};
BandRadianceResult BandRadiance(double temperature_K, double lo_um, double hi_um,
                                const SpectralResponse& response = {});

// L(T) tabulated over [t_min_K, t_max_K] and its inverse. Outside the table both fall back to
// direct quadrature (and Newton's method for the inverse), so every temperature > 0 works.
class PlanckTable {
 public:
  PlanckTable(double lo_um, double hi_um, SpectralResponse response = {}, double t_min_K = 150,
              double t_max_K = 1200, double step_K = 0.5);

  // L(T) in W m^-2 sr^-1.
  double Radiance(double temperature_K) const;
  // dL/dT in W m^-2 sr^-1 K^-1.
  double Derivative(double temperature_K) const;
  // The temperature whose band radiance is `radiance` (> 0), K; the inverse of Radiance to
  // < 1e-9 K inside the table.
  double Temperature_K(double radiance) const;

  double lo_um() const { return lo_um_; }
  double hi_um() const { return hi_um_; }

 private:
  // Cubic Hermite on interval i at s in [0, 1]: value (and derivative per K when d != nullptr).
  double Hermite(int i, double s, double* d = nullptr) const;

  double lo_um_, hi_um_;
  SpectralResponse response_;
  double t_min_K_, step_K_;
  std::vector<double> radiance_;    // [node]: L at t_min + i step
  std::vector<double> derivative_;  // [node]: dL/dT there
  // The inverse on a uniform radiance grid (cubic Hermite with slopes 1 / (dL/dT)), polished by
  // Newton steps on the forward table.
  double inv_lo_ = 0, inv_step_ = 0;
  std::vector<double> inv_T_;      // [node]: T at inv_lo + i inv_step
  std::vector<double> inv_slope_;  // [node]: dT/dL there
  double SolveInterval(double radiance) const;
};

}  // namespace tofir::sensors
