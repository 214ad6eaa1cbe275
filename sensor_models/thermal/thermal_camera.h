// LWIR microbolometer camera (FLIR A300), DESIGN.md "Thermal camera (FLIR A300)" and
// docs/thermal.md. Camera: the distorted pinhole model; each pixel's footprint is sampled
// adaptively (its four corners where their radiance bounds the footprint mean within NETD/4, a
// textured patch or four quarters where one surface's texture needs it, 16 stratified rays
// where the radiance changes at an edge or in a mirror image and on curved mirrors, 4 in a
// quarter that needs them). Mirror rays reflect about the hit's shading normal.
// Response: per ray the in-band radiance
//   L = tau [eps L(T_s) + (1 - eps) L_refl] + (1 - tau) L(T_medium)
//   L_refl = s L_mirror + (1 - s) L(T_air)        (s = Material::specularity_lwir)
// with L the band-integrated Planck radiance (sensor_models/thermal/planck.h), T_s from
// sensor_models/thermal/surface_temperature.h, tau the LWIR transmittance of the medium along the
// ray (mist, dust: sensor_models/media/participating_medium.h) at air temperature, and L_mirror the
// radiance traced along the mirror direction (up to 3 bounces). Rays that hit nothing see
// surroundings at air temperature. Film: Gaussian PSF (diffraction + defocus), bolometer lag,
// vignetting, temporal (NETD) and fixed-pattern noise, 14-bit ADC, then either the radiometric
// calibration (apparent temperature) or automatic gain/offset (relative counts).
//
//   parameter             units  default (A300)   meaning / source
//   band_um               um     7.5 13           spectral band (datasheet)
//   netd_k                K      0.05             temporal noise, 1 sigma, at 30 C (datasheet)
//   accuracy_k            K      2                datasheet accuracy (informational only)
//   focal_length_mm       mm     18               (datasheet)
//   f_number              -      1.3              (datasheet); diffraction sigma 0.42 lambda N
//   pixel_pitch_um        um     25               (datasheet)
//   psf_sigma_px          px     0.7              extra Gaussian blur (defocus, aberrations),
//                                                 added in quadrature to diffraction (estimate)
//   vignetting            -      0.1              signal loss in the image corners, model
//                                                 V = 1 - v (rho / rho_corner)^2 (estimate)
//   fpn_sigma_k           K      0.02             per-pixel offset residual after NUC (estimate)
//   fpn_row_col_sigma_k   K      0.01             row and column offset residuals (estimate)
//   fpn_gain_sigma        -      0.005            per-pixel relative gain residual (estimate)
//   time_constant_s       s      0.012            bolometer thermal time constant (estimate);
//                                                 0 = no lag
//   adc_bits              bit    14               (datasheet)
//   range_k               K      253.15 393.15    calibrated range -20..120 C (datasheet; the
//                                                 0..350 C range is an override)
//   output_mode           -      radiometric      radiometric | relative
//   drift_k               K      0.5              relative mode: amplitude of the slow offset
//                                                 drift (no shutter correction; estimate)
//   drift_period_s        s      600              relative mode: period of that drift (estimate)
//   agc_time_constant_s   s      1.0              relative mode: AGC smoothing (estimate)
//   samples_per_pixel     -      16               footprint rays of a supersampled pixel (n x n)
//   sampling              -      adaptive         adaptive | brute_force
//   max_range_m           m      500              rays end there (camera key)
//
// Rendering is deterministic: jitter and noise come from core::UniformAt keyed by
// (seed, stream, frame, sensor, pixel, sample, dimension); the fixed pattern by (seed, sensor,
// pixel) only. Pixels are independent until the PSF, which runs in a fixed order, so frames are
// byte-identical for every thread count.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/camera_model.h"
#include "core/image.h"
#include "core/math.h"
#include "core/thermal_frame.h"
#include "scenes/world/ray_scene.h"
#include "scenes/world/world.h"
#include "sensor_models/media/participating_medium.h"
#include "sensor_models/rig/sensor_preset.h"
#include "sensor_models/sensor.h"
#include "sensor_models/thermal/planck.h"

namespace tofir::sensors {

enum class ThermalSampling { kAdaptive, kBruteForce };

struct ThermalParameters {
  core::CameraIntrinsics intrinsics = core::CameraIntrinsics::FromFov(320, 240, 25.0, 18.8);
  double max_range_m = 500;
  std::array<double, 2> band_um{7.5, 13.0};
  SpectralResponse spectral_response;  // empty = flat over the band
  double netd_k = 0.05;
  double accuracy_k = 2.0;
  double focal_length_mm = 18;
  double f_number = 1.3;
  double pixel_pitch_um = 25;
  double psf_sigma_px = 0.7;
  double vignetting = 0.1;
  double fpn_sigma_k = 0.02;
  double fpn_row_col_sigma_k = 0.01;
  double fpn_gain_sigma = 0.005;
  double time_constant_s = 0.012;
  int adc_bits = 14;
  std::array<double, 2> range_k{253.15, 393.15};
  core::ThermalMode output_mode = core::ThermalMode::kRadiometric;
  double drift_k = 0.5;
  double drift_period_s = 600;
  double agc_time_constant_s = 1.0;
  int samples_per_pixel = 16;
  ThermalSampling sampling = ThermalSampling::kAdaptive;
  // Temporal noise, fixed-pattern noise and drift; off gives the ideal detector (the ADC still
  // quantises: counts are integers).
  bool noise = true;

  // From a `thermal` preset (after scenario overrides); core::Error if the preset is not thermal.
  static ThermalParameters FromPreset(const SensorPreset& preset);
  // core::Error naming the parameter when a value is out of range.
  void Validate() const;
};

// What one Render did.
struct ThermalRenderStats {
  int64_t rays = 0;             // all rays traced
  int64_t primary_rays = 0;     // corner and footprint rays
  int64_t reflection_rays = 0;  // mirror rays of specular surfaces
  int64_t edge_pixels = 0;      // pixels supersampled with rays (adaptive)
  int64_t texture_pixels = 0;   // pixels supersampled on a planar patch without rays (adaptive)
  int64_t refined_pixels = 0;   // pixels split into four quarters by 5 more rays, a quarter that
                                // needs rays tracing its strata (adaptive)
  int64_t pixels = 0;           // pixels rendered, PSF margin included
  // When not null, receives a copy of every ray traced (for the bare-Embree baseline of
  // bench/sensor_bench.cc); the order is that of tracing and varies with the thread count.
  std::vector<scenes::Ray>* ray_log = nullptr;
};

// State a camera carries from frame to frame (held by the caller, MuJoCo style): the bolometer
// signal for the time-constant lag and the AGC limits of relative mode. A default-constructed
// state means "no history": the first frame starts settled.
struct ThermalState final : SensorState {
  bool valid = false;
  double time_s = 0;              // time of the last frame, s
  std::vector<double> signal;     // lagged optical radiance (H x W), W m^-2 sr^-1
  double agc_lo = 0, agc_hi = 0;  // smoothed AGC limits, raw counts
};

class ThermalCamera final : public Sensor {
 public:
  explicit ThermalCamera(const ThermalParameters& params, ParticipatingMedium medium = {});

  // Renders one frame: poses the scene at exposure.time_s (scene->SetPose), traces, and runs
  // the film. `world` is the world `scene` was built from (materials, temperatures). With a
  // `state`, the bolometer lag and AGC smoothing use the previous frame and the state is
  // updated; frames must then come in increasing time. `out` is resized when its size differs.
  // `workspace` (from MakeWorkspace; nullptr: a temporary one) holds the footprint corners and
  // the fixed pattern of the last (seed, sensor) between frames.
  void Render(const scenes::World& world, scenes::RayScene* scene, const scenes::PoseSource& poses,
              const CameraPoseFn& X_WC, const Exposure& exposure, int threads,
              core::ThermalFrame* out, ThermalState* state = nullptr,
              ThermalRenderStats* stats = nullptr, SensorWorkspace* workspace = nullptr) const;

  // Sensor: one snapshot window; the state is a ThermalState.
  std::unique_ptr<SensorState> MakeState() const override;
  std::unique_ptr<SensorWorkspace> MakeWorkspace() const override;
  void Render(const RenderContext& context, const Exposure& exposure, SensorState* state,
              SensorWorkspace* workspace, SensorFrame* frame) const override;

  const ThermalParameters& params() const { return params_; }
  const ParticipatingMedium& medium() const { return medium_; }
  const PlanckTable& planck() const { return planck_; }
  // Diffraction PSF sigma 0.42 lambda_c N / pitch (lambda_c = band centre), px.
  double DiffractionSigma_px() const;
  // Total PSF sigma: diffraction and psf_sigma_px in quadrature, px.
  double PsfSigma_px() const { return psf_sigma_px_; }
  // Pixels rendered beyond each image border so that the PSF sees the scene outside the image.
  int margin_px() const { return margin_; }
  // Relative illumination V at pixel (u, v): 1 - vignetting (rho / rho_corner)^2.
  double Vignetting(int u, int v) const;
  // Temporal noise sigma in radiance units: NETD * dL/dT at 30 C, W m^-2 sr^-1.
  double NoiseRadiance() const { return noise_radiance_; }
  // ADC gain, counts per W m^-2 sr^-1: the calibrated range fills the counts.
  double CountsPerRadiance() const { return counts_per_radiance_; }

 private:
  ThermalParameters params_;
  ParticipatingMedium medium_;
  PlanckTable planck_;
  double psf_sigma_px_ = 0;
  int margin_ = 0;
  std::vector<double> psf_kernel_;  // normalised 1-D Gaussian, 2 margin + 1 taps
  double noise_radiance_ = 0;
  double counts_per_radiance_ = 0;
  double range_lo_radiance_ = 0;  // L(range_k[0])
  // The residual fixed pattern of one (seed, sensor) in radiance units: per-pixel relative
  // gain and offset (H x W), column then row offsets (W + H).
  struct FixedPattern {
    bool valid = false;
    uint64_t seed = 0, sensor_id = 0;
    std::vector<double> gain, offset, row_col;
  };
  struct Workspace;
  // The pattern of (seed, sensor_id) in `pattern`, computed unless it already holds it.
  void FixedPatternFor(uint64_t seed, uint64_t sensor_id, FixedPattern* pattern) const;

  std::vector<double> vignetting_;        // H x W: Vignetting(u, v)
  std::vector<core::Vec3> corner_dir_C_;  // (Wp + 1) x (Hp + 1) footprint corners, unit
  std::vector<core::Vec3> centre_dir_C_;  // Wp x Hp pixel centres, unit (Wp = W + 2 margin)
};

// The normalised 1-D Gaussian of a sigma in pixels, integrated over each pixel, radius
// ceil(3 sigma) taps each side (a single tap 1 for sigma 0): the taps sum to 1, so the PSF
// conserves energy.
std::vector<double> GaussianKernel(double sigma_px);
// Separable convolution of an in_w x in_h image (row-major) with a symmetric 1-D kernel of
// 2 r + 1 taps, keeping only the pixels the whole kernel covers ("valid"): the output is
// (in_w - 2 r) x (in_h - 2 r). Fixed summation order (deterministic).
void ConvolveValid(const std::vector<double>& in, int in_w, int in_h,
                   const std::vector<double>& kernel, std::vector<double>* out);

// The images `tofir render` writes for a thermal sensor.
struct ThermalPngImages {
  core::ImageU16 centi_kelvin;  // <sensor>_cK.png: temperature x 100, 0 where invalid (and in
                                // relative mode, which has no temperature)
  core::ImageU16 counts;        // <sensor>_counts.png: the 14-bit counts
  core::ImageU8 preview;        // <sensor>_preview.png: RGB (H x W x 3), inferno colour map
};
// Default range of the preview colour map, K: 15-40 C (rock, clothing and skin all visible).
constexpr double kPreviewMin_K = 288.15;
constexpr double kPreviewMax_K = 313.15;
// Apparent temperature in centi-Kelvin, rounded, 0 where NaN, clamped to [1, 65535].
core::ImageU16 ThermalCentiKelvin(const core::ThermalFrame& frame);
// The preview: radiometric frames map [min_K, max_K] linearly onto OpenCV's COLORMAP_INFERNO
// (black where invalid); relative frames map counts [0, counts_max] onto it.
core::ImageU8 ThermalPreview(const core::ThermalFrame& frame, double min_K = kPreviewMin_K,
                             double max_K = kPreviewMax_K);
ThermalPngImages ThermalFrameToPngImages(const core::ThermalFrame& frame,
                                         double preview_min_K = kPreviewMin_K,
                                         double preview_max_K = kPreviewMax_K);

}  // namespace tofir::sensors
