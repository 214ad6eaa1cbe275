// The ToF camera's film: electrons, noise, saturation, ADC and demodulation.
#include "sensor_models/tof/tof_film.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/rng.h"
#include "core/threading.h"

namespace tofir::sensors::internal {
namespace {

// Confidence = SNR^2 / (SNR^2 + kSnrHalf^2): 0.5 at a phase SNR of 10 (sigma_phi = 0.1 rad).
constexpr double kSnrHalf = 10.0;

void Fit(core::ImageF* image, int w, int h, int c = 1) {
  if (image->width() != w || image->height() != h || image->channels() != c) {
    *image = core::ImageF(w, h, c);
  }
}

// The film's constants of a frame.
struct Film {
  double dn_max = 0;         // largest ADC count
  double gain = 0;           // e- per DN
  double cd_half = 0;        // c_d / 2
  double read_var = 0;       // s_r^2, e-^2
  double range_per_rad = 0;  // c / (4 pi f), m
};

// The four buckets' electrons of pixel p at (u, v) into C and out->bucket_e: the mean
// C_k = (N + N_amb) / 2 + (c_d / 2) Re(Z e^{i k pi / 2}), shot and read noise, the full well and
// the ADC. True when a bucket saturated.
bool BucketElectrons(const FrameRenderer& R, const Film& film, const std::vector<Light>* light,
                     int64_t p, int u, int v, double C[4], core::ToFFrame* out) {
  const ToFParameters& P = R.P;
  const uint64_t noise_stream = static_cast<uint64_t>(core::Stream::kSensorNoise);
  const double k_pix = R.electrons[p];
  bool saturated = false;
  for (int k = 0; k < 4; ++k) {
    const Light& l = light[k][p];
    const cd rot = k == 0 ? cd(1, 0) : k == 1 ? cd(0, 1) : k == 2 ? cd(-1, 0) : cd(0, -1);
    double mean = k_pix * (0.5 * (l.n + l.amb) + film.cd_half * (l.z * rot).real());
    mean = std::max(0.0, mean);
    double electrons = mean;
    if (P.noise) {
      // Both Box-Muller outputs of one key: the read noise and the shot noise's normal.
      double read, shot;
      core::NormalPairAt(R.Key(noise_stream, p, k, 1), &read, &shot);
      electrons = PoissonAt(mean, R.Key(noise_stream, p, k, 0), shot) + P.read_noise_e * read;
    }
    electrons = std::clamp(electrons, 0.0, P.full_well_e);
    if (electrons >= P.full_well_e) saturated = true;
    if (P.noise) electrons = std::min(film.dn_max, std::round(electrons / film.gain)) * film.gain;
    C[k] = electrons;
    out->bucket_e[k].at(u, v) = static_cast<float>(electrons);
  }
  return saturated;
}

// Lange 2000: phi = atan2(C3 - C1, C0 - C2), A = |.| / 2, B = mean; the pixel at (u, v) along
// `dir` is valid when not saturated, A > 0 and its SNR reaches min_snr (NaN and 0 otherwise).
void Demodulate(const ToFParameters& P, const Film& film, const double C[4], bool saturated,
                const Vec3& dir, int u, int v, core::ToFFrame* out) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const double y = C[3] - C[1], x = C[0] - C[2];
  double phi = std::atan2(y, x);
  if (phi < 0) phi += 2 * core::kPi;
  const double A = 0.5 * std::sqrt(x * x + y * y);
  const double B = 0.25 * (C[0] + C[1] + C[2] + C[3]);
  const double snr = std::sqrt(2.0) * A / std::sqrt(std::max(B + film.read_var, 1e-30));
  out->amplitude_e.at(u, v) = static_cast<float>(A);
  out->offset_e.at(u, v) = static_cast<float>(B);
  out->saturated.at(u, v) = saturated ? 1 : 0;
  const bool valid = !saturated && snr >= P.min_snr && A > 0;
  if (!valid) {
    out->distance_m.at(u, v) = nan;
    out->depth_m.at(u, v) = nan;
    out->confidence.at(u, v) = 0;
    for (int c = 0; c < 3; ++c) out->points_C.at(u, v, c) = nan;
    return;
  }
  const double d = film.range_per_rad * phi;
  out->distance_m.at(u, v) = static_cast<float>(d);
  out->depth_m.at(u, v) = static_cast<float>(d * dir.z());
  out->confidence.at(u, v) = static_cast<float>(snr * snr / (snr * snr + kSnrHalf * kSnrHalf));
  for (int c = 0; c < 3; ++c) out->points_C.at(u, v, c) = static_cast<float>(d * dir[c]);
}

}  // namespace

double PoissonAt(double mean, uint64_t key, double normal) {
  if (!(mean > 0)) return 0;
  if (mean < 50) {
    core::Rng rng(key);
    const double limit = std::exp(-mean);
    double prod = rng.Uniform();
    int k = 0;
    while (prod > limit) {
      ++k;
      prod *= rng.Uniform();
    }
    return k;
  }
  return std::max(0.0, std::round(mean + std::sqrt(mean) * normal));
}

void SizeFrame(const ToFCamera& cam, const Exposure& exposure, core::ToFFrame* out) {
  const ToFParameters& P = cam.params();
  const int W = P.intrinsics.width, H = P.intrinsics.height;
  Fit(&out->distance_m, W, H);
  Fit(&out->depth_m, W, H);
  Fit(&out->amplitude_e, W, H);
  Fit(&out->offset_e, W, H);
  Fit(&out->confidence, W, H);
  Fit(&out->points_C, W, H, 3);
  for (core::ImageF& b : out->bucket_e) Fit(&b, W, H);
  if (out->saturated.width() != W || out->saturated.height() != H) {
    out->saturated = core::ImageU8(W, H);
  }
  out->frame_index = exposure.frame_index;
  out->time_s = exposure.time_s;
  for (int k = 0; k < 4; ++k) out->bucket_start_s[k] = exposure.time_s + cam.BucketOffset_s(k);
  out->integration_time_s = P.integration_time_s;
  out->modulation_mhz = P.modulation_mhz;
  out->unambiguous_range_m = cam.UnambiguousRange_m();
  out->conversion_gain_e_per_dn = P.full_well_e / (std::ldexp(1.0, P.adc_bits) - 1);
}

void DevelopFilm(const FrameRenderer& R, const std::vector<Light>* light, core::ToFFrame* out) {
  const ToFParameters& P = R.P;
  const int W = R.W;
  Film film;
  film.dn_max = std::ldexp(1.0, P.adc_bits) - 1;
  film.gain = P.full_well_e / film.dn_max;
  film.cd_half = 0.5 * P.demodulation_contrast;
  film.read_var = P.read_noise_e * P.read_noise_e;
  film.range_per_rad = core::kSpeedOfLight_mps / (4 * core::kPi * P.modulation_mhz * 1e6);
  core::ParallelFor(W * R.H, 256, R.threads, [&](int64_t p0, int64_t p1) {
    for (int64_t p = p0; p < p1; ++p) {
      const int u = static_cast<int>(p % W), v = static_cast<int>(p / W);
      double C[4];
      const bool saturated = BucketElectrons(R, film, light, p, u, v, C, out);
      Demodulate(P, film, C, saturated, R.centre_dir_C[p], u, v, out);
    }
  });
}

}  // namespace tofir::sensors::internal
