// Structured-light depth camera (Microsoft Kinect v1 / PrimeSense), DESIGN.md "Structured light
// (Kinect v1)" and docs/structured_light.md. Camera: the distorted pinhole model of the IR
// camera, one ray per pixel centre (the sensor's depth is the winner of a correlation over a
// window, not an average over the pixel footprint), moved by the lateral noise where the window
// straddles a depth edge. Projector: a point at +b along the camera x axis; a surface point the
// projector cannot see (its shadow ray is blocked) carries no pattern and has no depth. Response:
//   d = b f / z (true z-depth), d' = d + sigma_d N(0, 1), d_q = step round(d' / step),
//   z_out = b f / d_q,
// with sigma_d chosen so that the reported depth has Nguyen et al. (2012)'s axial noise
//   sigma_z(z, theta) = a + c1 (z - z0)^2 + (c2 / sqrt z) theta^2 / (pi/2 - theta)^2   [m],
// quantisation included: sigma_d = (d / z) sqrt(max(0, sigma_z^2 - dz^2 / 12)), dz = z^2 step / (b
// f) the depth step. Lateral noise (Nguyen 2012): sigma_L = l0 + l1 theta / (pi/2 - theta) px, a
// Gaussian shift of the pixel's sample point that matters only where it crosses onto another
// surface (the depth edges jitter by sigma_L). Invalid, first failing test in this order: no
// return, self-shadow, incidence beyond max_incidence_deg at the camera or at the projector,
// pattern contrast below contrast_threshold in a medium, disparity outside the valid range,
// projector shadow (the shadow ray, traced last and only for pixels that pass the rest). Rays
// that cannot change the frame are not traced (valid_depth_bound_m(), docs/structured_light.md);
// the frame is bit-identical to full tracing. Contrast:
//   C = S / (S + B),  S = (rho / pi) cos(theta_p) exp(-tau_p - tau_c) / r_p^2,
//   B = int_0^r beta_pi(s) xi(s) exp(-2 tau(s)) / s^2 ds   (ParticipatingMedium::BackscatterAlong)
// per unit projector intensity: S is the patterned radiance of the surface, B the unpatterned
// haze the projector's light scatters back from the medium along the pixel ray (its dots land at
// a different disparity at every depth, so they average out). The medium changes which pixels
// are valid, never their disparity: the depth stays unbiased.
//
//   parameter                  units   default (kinect_v1)  meaning / source
//   baseline_m                 m       0.075         b (Khoshelham & Elberink 2012)
//   disparity_step_px          px      0.125         1/8 px (Khoshelham & Elberink 2012)
//   valid_range_m              m       0.8 4.0       default mode (near mode 0.4/0.5-3 m; up to
//                                                    ~6 m with OpenNI's extended range)
//   axial_noise_coeffs         m, 1/m, m  0.0012 0.0019 0.4  [a, c1, z0] (Nguyen 2012)
//   axial_noise_angle_coeff    m^1.5   0.0001        c2 (Nguyen 2012, fit for 10-60 deg)
//   lateral_noise_coeffs_px    px      0.8 0.035     [l0, l1] (Nguyen 2012)
//   max_incidence_deg          deg     80            grazing limit at camera and projector
//                                                    (estimate: Nguyen 2012 measured to ~80 deg)
//   projector_wavelength_nm    nm      830           pattern wavelength (informational)
//   contrast_threshold         -       0.1           C below which the pixel drops out (estimate)
//   overlap_distance_m         m       0.1           r0 of the projector-camera overlap xi(s) in
//                                                    B (estimate, about the baseline's scale)
//   max_range_m                m       10            rays end there (camera key)
// Focal length f = fx of the intrinsics (580 px from the preset's field of view).
//
// Rendering is deterministic: noise and jitter come from core::UniformAt keyed by
// (seed, stream, frame, sensor, pixel, dimension), rays are traced in packets whose composition
// does not depend on the thread count, so frames are byte-identical for every thread count.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/camera_model.h"
#include "core/depth_frame.h"
#include "core/image.h"
#include "core/math.h"
#include "scenes/world/ray_scene.h"
#include "scenes/world/world.h"
#include "sensor_models/media/participating_medium.h"
#include "sensor_models/rig/sensor_preset.h"
#include "sensor_models/sensor.h"

namespace tofir::sensors {

struct StructuredLightParameters {
  core::CameraIntrinsics intrinsics =
      core::CameraIntrinsics::FromFov(640, 480, 57.7732, 44.9589);  // f = 580 px
  double max_range_m = 10;
  double baseline_m = 0.075;
  double disparity_step_px = 0.125;
  std::array<double, 2> valid_range_m{0.8, 4.0};
  std::array<double, 3> axial_noise_coeffs{0.0012, 0.0019, 0.4};
  double axial_noise_angle_coeff = 0.0001;
  std::array<double, 2> lateral_noise_coeffs_px{0.8, 0.035};
  double max_incidence_deg = 80;
  double projector_wavelength_nm = 830;
  double contrast_threshold = 0.1;
  double overlap_distance_m = 0.1;
  // Axial (disparity) and lateral noise; off gives the noise-free quantised disparity.
  bool noise = true;

  // From a `structured_light` preset (after scenario overrides); core::Error if the preset is
  // not structured_light.
  static StructuredLightParameters FromPreset(const SensorPreset& preset);
  // core::Error naming the parameter when a value is out of range.
  void Validate() const;
};

// Why a pixel has no depth (simulation diagnostics; the sensor itself reports only 0).
enum class DepthInvalid : uint8_t {
  kValid = 0,
  kNoReturn = 1,    // the ray hit nothing within max_range_m
  kShadow = 2,      // the projector cannot see the point
  kGrazing = 3,     // incidence beyond max_incidence_deg at the camera or the projector
  kOutOfRange = 4,  // disparity outside the valid range
  kLowContrast = 5  // pattern contrast below contrast_threshold (medium)
};

// What one Render did.
struct StructuredLightRenderStats {
  int64_t rays = 0;          // all rays traced
  int64_t primary_rays = 0;  // pixel-centre rays
  int64_t lateral_rays = 0;  // lateral-noise rays of pixels near depth edges (with re-traces)
  int64_t shadow_rays = 0;   // any-hit rays to the projector (pixels passing every other test)
  std::array<int64_t, 6> pixels_by_reason{};  // indexed by DepthInvalid
  // When not null, receives a copy of every ray traced (for the bare-Embree baseline of
  // bench/sensor_bench.cc); the order is that of tracing and varies with the thread count.
  std::vector<scenes::Ray>* ray_log = nullptr;
};

// Per-pixel diagnostics of one Render (not part of the sensor's output).
struct StructuredLightDiagnostics {
  core::ImageU8 reason;   // DepthInvalid per pixel (H x W)
  core::ImageF contrast;  // pattern contrast C in [0, 1] (H x W): computed in a medium for the
                          // pixels that pass the self-shadow and grazing tests (projector-shadowed
                          // ones included); 1 elsewhere with a return, 0 without
};

class StructuredLightCamera final : public Sensor {
 public:
  explicit StructuredLightCamera(const StructuredLightParameters& params,
                                 ParticipatingMedium medium = {});

  // Renders one frame: poses the scene at exposure.time_s (scene->SetPose), traces the pixel,
  // lateral-noise and shadow rays and forms depth and disparity. `world` is the world `scene`
  // was built from (materials). `out` (and `diagnostics`) are resized when their size differs.
  // `workspace` (from MakeWorkspace; nullptr: a temporary one) holds the pixel samples between
  // frames.
  void Render(const scenes::World& world, scenes::RayScene* scene, const scenes::PoseSource& poses,
              const CameraPoseFn& X_WC, const Exposure& exposure, int threads,
              core::StructuredLightFrame* out, StructuredLightRenderStats* stats = nullptr,
              StructuredLightDiagnostics* diagnostics = nullptr,
              SensorWorkspace* workspace = nullptr) const;

  // Sensor: one snapshot window; no state.
  std::unique_ptr<SensorWorkspace> MakeWorkspace() const override;
  void Render(const RenderContext& context, const Exposure& exposure, SensorState* state,
              SensorWorkspace* workspace, SensorFrame* frame) const override;

  const StructuredLightParameters& params() const { return params_; }
  const ParticipatingMedium& medium() const { return medium_; }
  // b f in px m: d = BaselineFocal() / z.
  double BaselineFocal() const { return params_.baseline_m * params_.intrinsics.fx; }
  // Nguyen 2012 axial noise sigma_z at z-depth z (m) and incidence theta (rad), m; the angle
  // term is applied up to the grazing limit.
  double AxialNoise_m(double z_m, double theta_rad) const;
  // Nguyen 2012 lateral noise at incidence theta (rad), px.
  double LateralNoise_px(double theta_rad) const;
  // Disparity noise sigma_d (px) added before quantisation so that the quantised depth has
  // AxialNoise_m: (d / z) sqrt(max(0, sigma_z^2 - dz^2 / 12)).
  double DisparityNoise_px(double z_m, double theta_rad) const;
  // Backscatter B (1/(m^2 sr), per unit projector intensity) along a pixel ray up to range r in
  // a homogeneous medium: the tabulated closed form (0 in clear air).
  double HomogeneousBackscatter(double range_m) const;
  // Radius (px) of the lateral shift: 3 sigma_L at the grazing limit; shifts are clamped to it.
  int lateral_radius_px() const { return lateral_radius_px_; }
  // The farthest z-depth (m) whose disparity can still land in the valid range, noise included:
  // the largest z with b f / z + n_max sigma_d(z, theta_max) >= d_min - step / 2, plus 1 cm
  // (n_max = sqrt(106 ln 2) = 8.57 bounds the Box-Muller normal of a 53-bit core::UniformAt;
  // 0 without noise), at most max_range_m. 4.27 m for kinect_v1 (4.03 m without noise).
  // Shifted rays stop there and pixels beyond it get no shadow ray (they are invalid anyway).
  double valid_depth_bound_m() const { return valid_depth_bound_m_; }

 private:
  StructuredLightParameters params_;
  ParticipatingMedium medium_;
  int lateral_radius_px_ = 0;
  double d_min_px_ = 0, d_max_px_ = 0;  // disparity limits of the valid range
  double valid_depth_bound_m_ = 0;
  double backscatter_step_m_ = 0.01;
  std::vector<double> backscatter_table_;  // B at i * backscatter_step_m_ (homogeneous media)
  std::vector<core::Vec3> centre_dir_C_;   // W x H pixel centres, unit, camera frame
};

// The 16-bit <sensor>_depth_mm.png image: z-depth rounded to the nearest mm, 0 where invalid.
core::ImageU16 StructuredLightDepthMillimetres(const core::StructuredLightFrame& frame);

}  // namespace tofir::sensors
