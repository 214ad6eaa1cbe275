// The adaptive sampling rule's smooth test (docs/tof.md "Adaptive sampling rule" 2): is the mean of
// a pixel's four footprint corners within kNoiseFraction of its noise of the footprint integral?
#include "sensor_models/tof/tof_frame_renderer.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tofir::sensors::internal {

double FrameRenderer::PhaseSigma(int p, const Light& l, double abs_z) const {
  const double A = electrons[p] * 0.5 * P.demodulation_contrast * abs_z;
  const double B = electrons[p] * 0.5 * (l.n + l.amb);
  if (!(A > 0)) return std::numeric_limits<double>::infinity();
  return std::sqrt(B + P.read_noise_e * P.read_noise_e) / (std::sqrt(2.0) * A);
}

double FrameRenderer::TangentMismatch(const Corner& a, const Corner& b) {
  const Vec3 n = a.n_W.cast<double>();
  const double denom = n.dot(b.d_W);
  if (std::abs(denom) < 1e-9) return std::numeric_limits<double>::infinity();
  const Vec3 o_b = b.p_W - b.r * b.d_W;
  return std::abs(b.r - n.dot(a.p_W - o_b) / denom);
}

bool FrameRenderer::Smooth(int p, const Corner* c[4], bool* patch) const {
  *patch = false;
  Light mean;
  for (int i = 0; i < 4; ++i) mean += c[i]->light * 0.25;
  bool all_miss = true, same = true;
  for (int i = 0; i < 4; ++i) {
    all_miss = all_miss && !c[i]->hit;
    same = same && c[i]->hit && c[i]->instance == c[0]->instance &&
           c[i]->material == c[0]->material && c[i]->part == c[0]->part;
  }
  if (all_miss) return true;  // the backscatter alone, a smooth function of the range limit
  const double z = Modulus(mean.z);
  const double budget = kNoiseFraction * PhaseSigma(p, mean, z);
  if (!(z > 0)) return false;
  const double limit = budget * z;
  if (same) {
    double lo = c[0]->r, hi = lo, w_lo = c[0]->surface_abs, w_hi = w_lo;
    cd s = 0;
    for (int i = 0; i < 4; ++i) {
      lo = std::min(lo, c[i]->r);
      hi = std::max(hi, c[i]->r);
      const double w = c[i]->surface_abs;
      w_lo = std::min(w_lo, w);
      w_hi = std::max(w_hi, w);
      s += 0.25 * c[i]->surface;
    }
    const double kdr = k_w * (hi - lo);
    if (kdr <= kMaxCornerPhaseSpread_rad && w_hi > 0) {
      // Corners 0 1 / 2 3: the four sides, each both ways.
      static constexpr int kSide[4][2] = {{0, 1}, {1, 3}, {3, 2}, {2, 0}};
      double m = 0;
      for (const auto& e : kSide) {
        m = std::max({m, TangentMismatch(*c[e[0]], *c[e[1]]), TangentMismatch(*c[e[1]], *c[e[0]])});
      }
      const double rho_w = (w_hi - w_lo) / (w_hi + w_lo);
      const double bound = rho_w * kdr + k_w * (hi - lo) * (hi - lo) / (6 * lo) +
                           kdr * kdr * kdr / 24 + kdr * kdr / 8 + 0.5 * k_w * m;
      if (bound * Modulus(s) <= limit) {
        *patch = true;
        return true;
      }
    }
  }
  // The diameter max |z_i - z_j| is at most the limit when no pair is above it (and it is a
  // number).
  for (int i = 0; i < 4; ++i) {
    for (int j = i + 1; j < 4; ++j) {
      if (AbsAbove(c[i]->light.z - c[j]->light.z, 1.0, limit)) return false;
    }
  }
  return limit >= 0;
}

}  // namespace tofir::sensors::internal
