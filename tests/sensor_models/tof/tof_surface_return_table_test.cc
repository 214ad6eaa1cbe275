// The ToF camera's table of a surface return's range factors against their closed form.
#include "sensor_models/tof/tof_surface_return_table.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>

#include "core/math.h"

namespace tofir::sensors {
namespace {

constexpr double kR0 = 0.1;                            // SR4000 LED overlap distance, m
const double kK30 = 4 * core::kPi * 30e6 / 299792458;  // 30 MHz wavenumber, rad/m

TEST(SurfaceReturnTableTest, MatchesTheClosedFormFarBelowTheNoise) {
  // Cubic Hermite on nodes h = r0 / 20 apart errs by h^4 / 384 max|f''''|: for g ~ 1 / r^2 that
  // is (h / r)^4 120 / 384 relative, 3e-8 at r = r0 and less beyond; near the lens g is smooth
  // on the scale r0. Stated: g and T within 1e-7 relative and the phase within 1e-8 rad from
  // 1 cm to the end of the table (ToF noise: sigma_phi ~ 1e-2 rad at best).
  for (double visibility : {0.0, 200.0, 20.0, 5.0}) {
    ParticipatingMedium m;
    if (visibility > 0) m.AddHomogeneous(MediumType::kMist, visibility);
    const double alpha = m.homogeneous_coefficients().alpha_nir_per_m;
    const SurfaceReturnTable table(m, 20.0, kK30, kR0);
    ASSERT_TRUE(table.valid());
    double worst_g = 0, worst_t = 0, worst_phase = 0;
    for (int i = 0; i <= 20000; ++i) {
      const double r = 0.01 + (20.0 - 0.01) * i / 20000.0 + 1e-5 * std::sin(i);
      if (r > 20.0) continue;
      const SurfaceReturn exact = SurfaceReturnTable::Exact(r, alpha, kK30, kR0);
      const SurfaceReturn t = table.At(r);
      worst_g = std::max(worst_g, std::abs(t.g / exact.g - 1));
      worst_t = std::max(worst_t, std::abs(t.t / exact.t - 1));
      worst_phase = std::max(worst_phase, std::abs(std::arg(t.phase / exact.phase)));
      EXPECT_NEAR(std::abs(t.phase), 1.0, 1e-8) << r;
    }
    EXPECT_LT(worst_g, 1e-7) << visibility;
    EXPECT_LT(worst_t, 1e-7) << visibility;
    EXPECT_LT(worst_phase, 1e-8) << visibility;
    // The exact factors themselves: xi T^2 / r^2 and e^{ikr}.
    const double r = 3.7, xi = std::pow(1 - std::exp(-r / kR0), 2);
    const SurfaceReturn e = SurfaceReturnTable::Exact(r, alpha, kK30, kR0);
    EXPECT_NEAR(e.g, xi * std::exp(-2 * alpha * r) / (r * r), 1e-15);
    EXPECT_NEAR(std::arg(e.phase), std::remainder(kK30 * r, 2 * core::kPi), 1e-12);
  }
}

TEST(SurfaceReturnTableTest, LocalMediaHaveNoTable) {
  ParticipatingMedium puff;
  puff.AddPuff(MediumType::kMist, 5, core::Vec3(2, 0, 0), 0.3);
  EXPECT_FALSE(SurfaceReturnTable(puff, 20.0, kK30, kR0).valid());
}

}  // namespace
}  // namespace tofir::sensors
