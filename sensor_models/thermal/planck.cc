#include "sensor_models/thermal/planck.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"

namespace tofir::sensors {
namespace {

constexpr double kLight_mps = 299792458.0;
// hc/k in um K (second radiation constant c2).
constexpr double kC2_umK = kPlanckConstant_Js * kLight_mps / kBoltzmann_J_per_K * 1e6;
// 2 h c^2 in W um^4 m^-2 sr^-1 (first radiation constant for radiance, c1L).
constexpr double kC1_Wum4 = 2 * kPlanckConstant_Js * kLight_mps * kLight_mps * 1e24;
// Gauss-Legendre, 8 points on [-1, 1] (Abramowitz & Stegun 25.4.30).
constexpr double kGaussX[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267,
                               0.9602898564975363};
constexpr double kGaussW[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745,
                               0.1012285362903763};
// Largest quadrature panel, um.
constexpr double kPanel_um = 1.0 / 16;

// B(lambda, T) per um and dB/dT.
void Planck(double lambda_um, double T, double* b, double* db) {
  const double x = kC2_umK / (lambda_um * T);
  const double l5 = std::pow(lambda_um, 5);
  const double em1 = std::expm1(x);
  *b = kC1_Wum4 / (l5 * em1);
  // dB/dT = B x e^x / ((e^x - 1) T).
  *db = *b * x * (em1 + 1) / (em1 * T);
}

}  // namespace

double SpectralResponse::At(double wavelength) const {
  if (empty()) return 1.0;
  if (wavelength < wavelength_um.front() || wavelength > wavelength_um.back()) return 0.0;
  const auto it = std::upper_bound(wavelength_um.begin(), wavelength_um.end(), wavelength);
  if (it == wavelength_um.end()) return response.back();
  const std::size_t i = static_cast<std::size_t>(it - wavelength_um.begin());
  if (i == 0) return response.front();
  const double s = (wavelength - wavelength_um[i - 1]) / (wavelength_um[i] - wavelength_um[i - 1]);
  return response[i - 1] + s * (response[i] - response[i - 1]);
}

void SpectralResponse::Validate() const {
  if (wavelength_um.size() != response.size()) {
    throw core::Error("spectral response: " + std::to_string(wavelength_um.size()) +
                      " wavelengths but " + std::to_string(response.size()) + " values");
  }
  for (std::size_t i = 0; i < wavelength_um.size(); ++i) {
    if (!(wavelength_um[i] > 0) || (i > 0 && !(wavelength_um[i] > wavelength_um[i - 1]))) {
      throw core::Error("spectral response: wavelengths must be > 0 and strictly increasing");
    }
    if (!(response[i] >= 0 && response[i] <= 1)) {
      throw core::Error("spectral response: values must be in [0, 1]");
    }
  }
}

double SpectralRadiance(double wavelength_um, double temperature_K) {
  double b = 0, db = 0;
  Planck(wavelength_um, temperature_K, &b, &db);
  return b;
}

BandRadianceResult BandRadiance(double temperature_K, double lo_um, double hi_um,
                                const SpectralResponse& response) {
  TOFIR_CHECK(temperature_K > 0 && lo_um > 0 && hi_um > lo_um);
  // Break points: the band ends and every response node inside the band.
  std::vector<double> breaks = {lo_um};
  for (double w : response.wavelength_um) {
    if (w > lo_um && w < hi_um) breaks.push_back(w);
  }
  breaks.push_back(hi_um);
  BandRadianceResult out;
  for (std::size_t k = 0; k + 1 < breaks.size(); ++k) {
    const double a = breaks[k], span = breaks[k + 1] - a;
    const int panels = std::max(1, static_cast<int>(std::ceil(span / kPanel_um)));
    const double h = span / panels;
    for (int p = 0; p < panels; ++p) {
      const double mid = a + (p + 0.5) * h, half = 0.5 * h;
      for (int g = 0; g < 4; ++g) {
        for (double sign : {-1.0, 1.0}) {
          const double lambda = mid + sign * half * kGaussX[g];
          const double r = response.At(lambda);
          if (r == 0) continue;
          double b = 0, db = 0;
          Planck(lambda, temperature_K, &b, &db);
          out.radiance += kGaussW[g] * half * r * b;
          out.derivative += kGaussW[g] * half * r * db;
        }
      }
    }
  }
  return out;
}

PlanckTable::PlanckTable(double lo_um, double hi_um, SpectralResponse response, double t_min_K,
                         double t_max_K, double step_K)
    : lo_um_(lo_um),
      hi_um_(hi_um),
      response_(std::move(response)),
      t_min_K_(t_min_K),
      step_K_(step_K) {
  if (!(lo_um > 0 && hi_um > lo_um)) {
    throw core::Error("band_um must be two increasing positive wavelengths");
  }
  response_.Validate();
  TOFIR_CHECK(t_min_K > 0 && t_max_K > t_min_K && step_K > 0);
  const int n = static_cast<int>(std::ceil((t_max_K - t_min_K) / step_K)) + 1;
  radiance_.resize(n);
  derivative_.resize(n);
  for (int i = 0; i < n; ++i) {
    const BandRadianceResult r = BandRadiance(t_min_K + i * step_K, lo_um, hi_um, response_);
    radiance_[i] = r.radiance;
    derivative_[i] = r.derivative;
  }
  if (!(radiance_.front() > 0)) {
    throw core::Error("spectral response is zero over the band: no radiance to measure");
  }
  // The inverse table: 4096 radiance nodes over the table's range.
  const int m = 4096;
  inv_lo_ = radiance_.front();
  inv_step_ = (radiance_.back() - inv_lo_) / (m - 1);
  inv_T_.resize(m);
  inv_slope_.resize(m);
  for (int i = 0; i < m; ++i) {
    const double L = i + 1 < m ? inv_lo_ + i * inv_step_ : radiance_.back();
    inv_T_[i] = SolveInterval(L);
    inv_slope_[i] = 1 / Derivative(inv_T_[i]);
  }
}

double PlanckTable::Hermite(int i, double s, double* d) const {
  // Cubic Hermite basis on [T_i, T_i+1] with end values and slopes (per K, scaled by h).
  const double p0 = radiance_[i], p1 = radiance_[i + 1];
  const double m0 = derivative_[i] * step_K_, m1 = derivative_[i + 1] * step_K_;
  const double s2 = s * s, s3 = s2 * s;
  if (d != nullptr) {
    *d = ((6 * s2 - 6 * s) * p0 + (3 * s2 - 4 * s + 1) * m0 + (-6 * s2 + 6 * s) * p1 +
          (3 * s2 - 2 * s) * m1) /
         step_K_;
  }
  return (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * m0 + (-2 * s3 + 3 * s2) * p1 +
         (s3 - s2) * m1;
}

double PlanckTable::Radiance(double T) const {
  const double x = (T - t_min_K_) / step_K_;
  const int last = static_cast<int>(radiance_.size()) - 1;
  if (!(x >= 0 && x <= last)) return BandRadiance(T, lo_um_, hi_um_, response_).radiance;
  const int i = std::min(last - 1, static_cast<int>(x));
  return Hermite(i, x - i);
}

double PlanckTable::Derivative(double T) const {
  const double x = (T - t_min_K_) / step_K_;
  const int last = static_cast<int>(radiance_.size()) - 1;
  if (!(x >= 0 && x <= last)) return BandRadiance(T, lo_um_, hi_um_, response_).derivative;
  const int i = std::min(last - 1, static_cast<int>(x));
  double d = 0;
  Hermite(i, x - i, &d);
  return d;
}

double PlanckTable::Temperature_K(double L) const {
  TOFIR_CHECK(L > 0);
  const int last = static_cast<int>(radiance_.size()) - 1;
  if (L >= radiance_.front() && L <= radiance_.back() && !inv_T_.empty()) {
    // Hermite on the inverse table, then Newton steps on the forward table until the step is
    // < 1e-10 T (one step at room temperature, up to three near 150 K where L(T) is steep).
    const int n = static_cast<int>(inv_T_.size());
    const double x = (L - inv_lo_) / inv_step_;
    const int i = std::clamp(static_cast<int>(x), 0, n - 2);
    const double s = x - i, s2 = s * s, s3 = s2 * s;
    double T = (2 * s3 - 3 * s2 + 1) * inv_T_[i] + (s3 - 2 * s2 + s) * inv_slope_[i] * inv_step_ +
               (-2 * s3 + 3 * s2) * inv_T_[i + 1] + (s3 - s2) * inv_slope_[i + 1] * inv_step_;
    for (int it = 0; it < 8; ++it) {
      const double y = (T - t_min_K_) / step_K_;
      const int j = std::clamp(static_cast<int>(y), 0, last - 1);
      double d = 0;
      const double step = (Hermite(j, y - j, &d) - L) / d;
      T -= step;
      if (std::abs(step) < 1e-10 * T) break;
    }
    return T;
  }
  return SolveInterval(L);
}

double PlanckTable::SolveInterval(double L) const {
  const int last = static_cast<int>(radiance_.size()) - 1;
  if (L >= radiance_.front() && L <= radiance_.back()) {
    // The interval holding L (radiance increases with T), then Newton on the cubic in s,
    // kept inside [lo, hi] by bisection (the cubic is monotone on the interval).
    const int i =
        std::clamp(static_cast<int>(std::upper_bound(radiance_.begin(), radiance_.end(), L) -
                                    radiance_.begin()) -
                       1,
                   0, last - 1);
    double lo = 0, hi = 1;
    double s = (L - radiance_[i]) / (radiance_[i + 1] - radiance_[i]);
    for (int it = 0; it < 50; ++it) {
      double d = 0;
      const double f = Hermite(i, s, &d) - L;
      if (f > 0) {
        hi = s;
      } else {
        lo = s;
      }
      double next = s - f / (d * step_K_);
      if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
      if (std::abs(next - s) < 1e-12) {
        s = next;
        break;
      }
      s = next;
    }
    return t_min_K_ + (i + s) * step_K_;
  }
  // Outside the table: Newton on the quadrature from the nearest table end (L is convex and
  // increasing in T, so Newton from above converges monotonically; a bracket keeps it safe).
  double T = L < radiance_.front() ? t_min_K_ : t_min_K_ + last * step_K_;
  double lo = L < radiance_.front() ? 1.0 : T, hi = L < radiance_.front() ? T : 1e5;
  for (int it = 0; it < 200; ++it) {
    const BandRadianceResult r = BandRadiance(T, lo_um_, hi_um_, response_);
    const double f = r.radiance - L;
    if (f > 0) {
      hi = T;
    } else {
      lo = T;
    }
    double next = T - f / r.derivative;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - T) < 1e-10 * T) return next;
    T = next;
  }
  return T;
}

}  // namespace tofir::sensors
