// Continuous-wave ToF camera (SwissRanger SR3100 / SR4000), DESIGN.md "Continuous-wave ToF" and
// docs/tof.md. Camera: the distorted pinhole model, each pixel's footprint sampled by stratified
// rays. Response: per ray the LED light returned by a Lambertian surface and by the medium's
// backscatter as a phasor, summed over the footprint (mixed / flying pixels). Film: four
// correlation buckets, each integrated over its own time interval with poses taken at that
// bucket's times (motion artefacts) and Embree motion blur inside it, then photo-electron noise,
// saturation, ADC and demodulation into distance, depth, amplitude, offset and confidence.
//
//   parameter                 units    default (SR4000)  meaning / source
//   modulation_mhz            MHz      30        f; unambiguous range c/(2f) (datasheet)
//   integration_time_s        s        0.003     per bucket (estimate; camera allows 0.3-25.8 ms)
//   readout_time_s            s        0.001     after each bucket (estimate)
//   focal_length_mm           mm       10        lens (datasheet)
//   pixel_pitch_um            um       40        pixel pitch (datasheet)
//   f_number                  -        1.4       lens aperture (estimate)
//   quantum_efficiency        -        0.25      QE x fill factor at 850 nm (estimate)
//   demodulation_contrast     -        0.5       c_d: bucket modulation depth (Lange 2000: 0.4-0.6)
//   led_wavelength_nm         nm       850       (datasheet)
//   led_power_w               W        1.0       optical power of the LED array (estimate)
//   led_half_angle_deg        deg      30        half-intensity half angle of I = I0 cos^m
//   led_overlap_distance_m    m        0.1       r0 of the near-field overlap xi (estimate)
//   ambient_irradiance_w_m2   W/m^2    0.005     in-band ambient irradiance on surfaces (lamps)
//   full_well_e               e-       100000    saturation per bucket (estimate)
//   read_noise_e              e-       50        RMS per bucket (estimate)
//   adc_bits                  bit      14        ADC resolution (estimate)
//   min_snr                   -        3         valid when 1/sigma_phi = sqrt2 A/sqrt(B+s_r^2) >=
//   it samples_per_pixel         -        16        footprint rays per pixel per bucket (square)
//   sampling                  -        adaptive  adaptive | brute_force (docs/tof.md)
//   multipath                 -        off       off | one_bounce (diffuse surface bounce)
//   multipath_samples         -        16        bounce rays per pixel when on
//   max_range_m               m        20        rays end there, or nearer in dense mist or dust
//                                                (MaxRangeAmplitudeBound_e, RayRange_m)
//
// Rendering is deterministic: all noise and jitter come from core::UniformAt keyed by
// (seed, stream, frame, sensor, pixel, sample, dimension), and pixels are independent, so
// frames are byte-identical for every thread count.
#pragma once

#include <complex>
#include <cstdint>
#include <functional>
#include <ostream>
#include <vector>

#include "core/camera_model.h"
#include "core/image.h"
#include "core/math.h"
#include "core/tof_frame.h"
#include "scenes/world/ray_scene.h"
#include "scenes/world/world.h"
#include "sensor_models/media/participating_medium.h"
#include "sensor_models/rig/sensor_preset.h"
#include "sensor_models/sensor.h"
#include "sensor_models/tof/tof_surface_return_table.h"

namespace tofir::sensors {

enum class ToFSampling { kAdaptive, kBruteForce };

struct ToFParameters {
  core::CameraIntrinsics intrinsics = core::CameraIntrinsics::FromFov(176, 144, 43.6, 34.6);
  double max_range_m = 20;
  double modulation_mhz = 30;
  double integration_time_s = 0.003;
  double readout_time_s = 0.001;
  double focal_length_mm = 10;
  double pixel_pitch_um = 40;
  double f_number = 1.4;
  double quantum_efficiency = 0.25;
  double demodulation_contrast = 0.5;
  double led_wavelength_nm = 850;
  double led_power_w = 1.0;
  double led_half_angle_deg = 30;
  double led_overlap_distance_m = 0.1;
  double ambient_irradiance_w_m2 = 0.005;
  double full_well_e = 100000;
  double read_noise_e = 50;
  int adc_bits = 14;
  double min_snr = 3;
  int samples_per_pixel = 16;
  ToFSampling sampling = ToFSampling::kAdaptive;
  bool multipath = false;
  int multipath_samples = 16;
  // Shot noise, read noise and ADC quantisation; off gives the ideal electrons (saturation stays).
  bool noise = true;

  // From a `tof` preset (after scenario overrides); core::Error if the preset is not tof.
  static ToFParameters FromPreset(const SensorPreset& preset);
  // core::Error naming the parameter when a value is out of range.
  void Validate() const;
};

// What one Render did.
struct ToFRenderStats {
  int64_t rays = 0;               // all rays traced (corner, footprint, multipath, lamps)
  int64_t primary_rays = 0;       // corner and footprint rays
  int64_t multipath_rays = 0;     // bounce and shadow rays
  int64_t lamp_rays = 0;          // pixel-centre and shadow rays of the lamps' ambient light
  int64_t edge_pixels = 0;        // pixel-buckets supersampled (adaptive)
  int64_t dynamic_pixels = 0;     // pixels re-traced per bucket (adaptive)
  int64_t predicted_corners = 0;  // corner returns of buckets 1-3 predicted from bucket 0's
                                  // corners moved rigidly, without a ray (adaptive)
  // When not null, receives a copy of every ray traced (for the bare-Embree baseline of
  // bench/sensor_bench.cc); the order is that of tracing and varies with the thread count.
  std::vector<scenes::Ray>* ray_log = nullptr;
};

// Start of bucket k's integration relative to the exposure start, s: each bucket integrates for
// integration_time_s, then reads out for readout_time_s.
double ToFBucketOffset_s(const ToFParameters& params, int k);

class ToFCamera final : public Sensor {
 public:
  explicit ToFCamera(const ToFParameters& params, ParticipatingMedium medium = {});

  // Renders one frame. Bucket k integrates over [t + k (t_int + t_ro), ... + t_int] with t =
  // exposure.time_s: the scene is posed at that interval's ends (scene->SetPose with motion
  // blur), so `scene` is left posed for bucket 3. `world` is the world `scene` was built from
  // (materials, actor bounds). `out` is resized when its size differs. `workspace` (from
  // MakeWorkspace; nullptr: a temporary one) holds the frame buffers between frames.
  void Render(const scenes::World& world, scenes::RayScene* scene, const scenes::PoseSource& poses,
              const CameraPoseFn& X_WC, const Exposure& exposure, int threads, core::ToFFrame* out,
              ToFRenderStats* stats = nullptr, SensorWorkspace* workspace = nullptr) const;

  // Sensor: the four buckets' integration windows; no state.
  std::vector<ExposureWindow> ExposureWindows() const override;
  std::unique_ptr<SensorWorkspace> MakeWorkspace() const override;
  void Render(const RenderContext& context, const Exposure& exposure, SensorState* state,
              SensorWorkspace* workspace, SensorFrame* frame) const override;

  const ToFParameters& params() const { return params_; }
  const ParticipatingMedium& medium() const { return medium_; }
  // Start of bucket k's integration relative to the exposure start, s (ToFBucketOffset_s).
  double BucketOffset_s(int k) const;
  // Unambiguous range c / (2 f), m.
  double UnambiguousRange_m() const;
  // k = 4 pi f / c: the phase of a direct return at range r is k r.
  double Wavenumber_per_m() const;
  // LED radiant intensity in W/sr at angle theta from the optical axis (cos_theta given):
  // I0 cos^m(theta), m from the half-intensity angle, I0 = P (m + 1) / (2 pi); within the field
  // of view from a table (1e-14 relative of the power law).
  double LedIntensity_w_sr(double cos_theta) const;
  // Photo-electrons per bucket integration per unit radiance (W m^-2 sr^-1) arriving at a pixel
  // on the optical axis: t_int QE lambda/(h c) A_lens Omega_pixel (times cos^4 off axis).
  double ElectronsPerRadiance() const;
  // The amplitude in electrons of a perfect (rho = 1) Lambertian target at normal incidence on
  // the optical axis at max_range_m in clear air: every return cut off by the range limit is
  // smaller than this (it falls as 1/r^2).
  double MaxRangeAmplitudeBound_e() const;
  // Where camera rays end, m: max_range_m, or nearer in a dense homogeneous medium, where the
  // most a ray could still bring back from farther (a white Lambertian target facing the camera
  // on the optical axis, and the backscatter beyond) moves any pixel's phase by at most
  // kNoiseFraction of its own noise, the shot noise of the backscatter before it included
  // (docs/tof.md, "Adaptive sampling rule", step 5).
  double RayRange_m() const { return ray_range_m_; }
  // The medium's backscatter against range at this camera's wavenumber and overlap, tabulated
  // once (valid() only for homogeneous media with backscatter).
  const HomogeneousBackscatterTable& backscatter_table() const { return backscatter_table_; }
  // A surface return's range factors, tabulated once (valid() for empty or homogeneous media).
  const SurfaceReturnTable& surface_table() const { return surface_table_; }
  // Both tables valid on the same nodes (one HermiteWeights serves both).
  bool tables_share_nodes() const { return tables_share_nodes_; }

 private:
  double AttenuatedRayRange_m() const;
  // Fills LedIntensity_w_sr's table (needs corner_dir_C_).
  void TabulateLedPattern();

  ToFParameters params_;
  ParticipatingMedium medium_;
  double led_exponent_ = 1;  // m of cos^m
  // LedIntensity_w_sr's table: nodes led_cos_lo_ + i led_cos_step_, intensity and slope.
  double led_cos_lo_ = 2, led_cos_step_ = 1;
  std::vector<double> led_node_, led_slope_;
  HomogeneousBackscatterTable backscatter_table_;  // of medium_ up to max_range_m
  SurfaceReturnTable surface_table_;               // of medium_ up to max_range_m
  bool tables_share_nodes_ = false;
  double ray_range_m_ = 0;                // RayRange_m()
  std::vector<core::Vec3> corner_dir_C_;  // (W+1) x (H+1) footprint corners, unit, camera frame
  std::vector<core::Vec3> centre_dir_C_;  // W x H pixel centres, unit, camera frame
  std::vector<double> corner_led_w_sr_;   // LedIntensity_w_sr towards each footprint corner
  // W x H: photo-electrons per bucket per unit radiance, ElectronsPerRadiance() x cos^4 (natural
  // vignetting: the pixel's solid angle and the lens' projected area).
  std::vector<double> pixel_electrons_;
};

// The 16-bit images `tofir render` writes (0 = invalid everywhere).
struct ToFPngImages {
  core::ImageU16 distance_mm;  // radial distance, mm
  core::ImageU16 depth_mm;     // z-depth, mm
  core::ImageU16 amplitude;    // amplitude in DN (A / gain), 0 where invalid
  core::ImageU16 confidence;   // confidence x 65535, 0 where invalid
  core::ImageU16 bucket[4];    // raw buckets in DN
};
ToFPngImages ToFFrameToPngImages(const core::ToFFrame& frame);

// Binary little-endian PLY of the valid points (camera frame, m) with their amplitude (e-) as a
// float property, in image row order.
void WritePointCloudPly(const core::ToFFrame& frame, std::ostream& out);

}  // namespace tofir::sensors
