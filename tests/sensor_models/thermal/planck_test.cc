// Tests of the band-integrated Planck radiance (sensor_models/thermal/planck.h): the reference
// values' (docs/references.md) reference values, agreement with an independent direct numerical
// integration, the table and its inverse, the derivative, and the spectral response.
#include "sensor_models/thermal/planck.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tofir::sensors {
namespace {

// Independent reference: composite Simpson over 200000 intervals of Planck's law written out
// here (W m^-2 sr^-1 m^-1, wavelengths in m). Simpson's error h^4/180 max|f''''| is < 1e-13
// relative at this step.
double DirectBandRadiance(double T, double lo_um, double hi_um) {
  const double h = 6.62607015e-34, c = 299792458.0, k = 1.380649e-23;
  auto B = [&](double l) {
    return 2 * h * c * c / std::pow(l, 5) / std::expm1(h * c / (l * k * T));
  };
  const int n = 200000;
  const double a = lo_um * 1e-6, b = hi_um * 1e-6, dx = (b - a) / n;
  double s = B(a) + B(b);
  for (int i = 1; i < n; ++i) s += (i % 2 ? 4 : 2) * B(a + i * dx);
  return s * dx / 3;
}

TEST(PlanckTest, ReferenceValuesOfDesign) {
  // docs/references.md: L(300 K) = 51.48, L(310.15 K) = 60.36 W m^-2 sr^-1 over 7.5-13 um (given to
  // 4 significant digits, so +-0.005).
  const PlanckTable table(7.5, 13.0);
  EXPECT_NEAR(table.Radiance(300.0), 51.48, 0.005);
  EXPECT_NEAR(table.Radiance(310.15), 60.36, 0.005);
  EXPECT_NEAR(BandRadiance(300.0, 7.5, 13.0).radiance, 51.48, 0.005);
}

TEST(PlanckTest, MatchesDirectNumericalIntegration) {
  const PlanckTable table(7.5, 13.0);
  // Inside the table (150-1200 K) and outside it (quadrature fallback).
  for (double T : {120.0, 200.0, 253.15, 293.15, 300.0, 310.15, 373.15, 600.0, 1000.0, 1500.0}) {
    const double ref = DirectBandRadiance(T, 7.5, 13.0);
    EXPECT_NEAR(table.Radiance(T) / ref, 1.0, 1e-6) << T;
    EXPECT_NEAR(BandRadiance(T, 7.5, 13.0).radiance / ref, 1.0, 1e-9) << T;
  }
}

TEST(PlanckTest, InverseAndDerivative) {
  const PlanckTable table(7.5, 13.0);
  for (double T = 100; T <= 1500; T += 7.3) {
    EXPECT_NEAR(table.Temperature_K(table.Radiance(T)), T, 1e-7 * T) << T;
    // Central difference of the quadrature (error ~ h^2 L''' / 6, < 1e-7 relative at h = 0.01).
    const double fd =
        (BandRadiance(T + 0.01, 7.5, 13.0).radiance - BandRadiance(T - 0.01, 7.5, 13.0).radiance) /
        0.02;
    EXPECT_NEAR(table.Derivative(T) / fd, 1.0, 1e-6) << T;
  }
  // At 30 C the A300 band gives 0.859 W m^-2 sr^-1 K^-1: 50 mK NETD is 0.043 W m^-2 sr^-1.
  EXPECT_NEAR(table.Derivative(303.15), 0.859, 0.001);
}

TEST(PlanckTest, GreySurfaceApparentTemperature) {
  // docs/references.md: emissivity 0.9 at 37 C reflecting 20 C surroundings reads 35.42 C.
  const PlanckTable table(7.5, 13.0);
  const double L = 0.9 * table.Radiance(310.15) + 0.1 * table.Radiance(293.15);
  EXPECT_NEAR(table.Temperature_K(L) - 273.15, 35.42, 0.005);
}

TEST(PlanckTest, SpectralResponse) {
  // A flat response over the band changes nothing.
  SpectralResponse flat{{7.5, 13.0}, {1.0, 1.0}};
  EXPECT_NEAR(BandRadiance(300, 7.5, 13.0, flat).radiance / BandRadiance(300, 7.5, 13.0).radiance,
              1.0, 1e-12);
  // R = 1 on [8, 12] and 0 outside is the 8-12 um band.
  SpectralResponse box{{8.0, 12.0}, {1.0, 1.0}};
  EXPECT_NEAR(BandRadiance(300, 7.5, 13.0, box).radiance / DirectBandRadiance(300, 8.0, 12.0), 1.0,
              1e-9);
  // A triangle 0 -> 1 -> 0 over 7.5-13 (peak at 10.25 um) gives about half the radiance, and the
  // table and its inverse follow the response.
  SpectralResponse tri{{7.5, 10.25, 13.0}, {0.0, 1.0, 0.0}};
  const PlanckTable t(7.5, 13.0, tri);
  const double ratio = t.Radiance(300) / BandRadiance(300, 7.5, 13.0).radiance;
  EXPECT_GT(ratio, 0.45);
  EXPECT_LT(ratio, 0.55);
  EXPECT_NEAR(t.Temperature_K(t.Radiance(305.5)), 305.5, 1e-7);
  EXPECT_THROW((SpectralResponse{{8.0, 7.0}, {1.0, 1.0}}).Validate(), std::exception);
  EXPECT_THROW((SpectralResponse{{8.0, 9.0}, {1.0, 1.5}}).Validate(), std::exception);
}

}  // namespace
}  // namespace tofir::sensors
