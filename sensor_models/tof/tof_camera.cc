// ToFCamera: parameters, the camera's constants, and Render, which drives the frame's buckets
// (sensor_models/tof/tof_frame_renderer.h) and the film: electrons, noise, ADC and demodulation.
#include "sensor_models/tof/tof_camera.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/error.h"
#include "core/rng.h"
#include "core/threading.h"
#include "sensor_models/camera/ray_tables.h"
#include "sensor_models/tof/tof_bucket_reuse.h"
#include "sensor_models/tof/tof_frame_renderer.h"

namespace tofir::sensors {
namespace {

using core::Transform;
using core::Vec3;
using internal::AbsAbove;
using internal::BucketMotion;
using internal::cd;
using internal::Corner;
using internal::FrameBuffers;
using internal::FrameRenderer;
using internal::kNoiseFraction;
using internal::kPacket;
using internal::Light;
using internal::MarkDynamicPixels;
using internal::Modulus;
using internal::PredictCorners;
using internal::SameTransform;

constexpr double kPlanck_Js = 6.62607015e-34;
// Footprints of at most this many rays keep their directions and LED intensities for the frame's
// later buckets (n_pix x this x 32 bytes per workspace: 13 MB for the SR4000).
constexpr int kCachedFootprintRays = 16;
// Confidence = SNR^2 / (SNR^2 + kSnrHalf^2): 0.5 at a phase SNR of 10 (sigma_phi = 0.1 rad).
constexpr double kSnrHalf = 10.0;

// Poisson sample of mean `mean`: Knuth's product method below 50 (uniforms from `key`), the
// normal approximation (rounded) above, with `normal` a standard normal, where its error in
// variance is < 1 %.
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

// The frame buffers kept between frames (FrameBuffers).
struct ToFWorkspace final : SensorWorkspace {
  FrameBuffers buffers;
};

void Fit(core::ImageF* image, int w, int h, int c = 1) {
  if (image->width() != w || image->height() != h || image->channels() != c) {
    *image = core::ImageF(w, h, c);
  }
}

}  // namespace

ToFParameters::ToFParameters() { LoadParameters(DefaultSensorPreset("tof"), this); }

ToFParameters ToFParameters::FromPreset(const SensorPreset& preset) {
  return ParametersFromPreset<ToFParameters>(preset, "tof");
}

void ToFParameters::Validate() const { CheckParameters(*this); }

ToFCamera::ToFCamera(const ToFParameters& params, ParticipatingMedium medium)
    : params_(params), medium_(std::move(medium)) {
  params_.Validate();
  // I = I0 cos^m(theta) with I(theta_half) = I0 / 2.
  led_exponent_ = std::log(0.5) / std::log(std::cos(core::DegToRad(params_.led_half_angle_deg)));
  backscatter_table_ = HomogeneousBackscatterTable(medium_, params_.max_range_m, Wavenumber_per_m(),
                                                   params_.led_overlap_distance_m);
  surface_table_ = SurfaceReturnTable(medium_, params_.max_range_m, Wavenumber_per_m(),
                                      params_.led_overlap_distance_m);
  tables_share_nodes_ = backscatter_table_.valid() && surface_table_.valid() &&
                        backscatter_table_.max_range_m() == surface_table_.max_range_m() &&
                        backscatter_table_.step_m() == surface_table_.step_m();
  corner_dir_C_ = FootprintCornerDirections(params_.intrinsics);
  centre_dir_C_ = PixelCentreDirections(params_.intrinsics);
  TabulateLedPattern();
  corner_led_w_sr_.resize(corner_dir_C_.size());
  for (std::size_t c = 0; c < corner_dir_C_.size(); ++c) {
    corner_led_w_sr_[c] = LedIntensity_w_sr(corner_dir_C_[c].z());
  }
  const double e_per_radiance = ElectronsPerRadiance();
  pixel_electrons_.resize(centre_dir_C_.size());
  for (std::size_t p = 0; p < centre_dir_C_.size(); ++p) {
    const double c2 = centre_dir_C_[p].z() * centre_dir_C_[p].z();
    pixel_electrons_[p] = e_per_radiance * c2 * c2;  // natural vignetting, cos^4
  }
  ray_range_m_ = AttenuatedRayRange_m();
}

// A ray cut at r leaves out at most |dZ| = I (1/pi + beta / (2 alpha)) xi(r) e^{-2 alpha r} / r^2
// of a pixel's phasor Z (radiance units: a white Lambertian target facing the camera, and the
// backscatter beyond r, int_r^inf beta e^{-2 alpha s} / s^2 ds <= beta e^{-2 alpha r} /
// (2 alpha r^2)), which moves its phase by at most |dZ| / |Z|. Its phase noise is sigma_phi =
// sqrt(B + s_r^2) / (sqrt2 A) with A = k (c_d / 2) |Z| and B >= k I dc(r) / 2 (the backscatter
// before r), so the error is at most kNoiseFraction sigma_phi when
//   |dZ| <= kNoiseFraction sqrt(k I dc(r) / 2 + s_r^2) / (sqrt2 k c_d / 2)
// for the pixel with the largest I and k (on the axis). The left side falls and the right side
// grows with r: bisection. Homogeneous media only: a local cloud beyond r could send back more
// backscatter than the bound allows.
double ToFCamera::AttenuatedRayRange_m() const {
  const double R = params_.max_range_m;
  const MediumCoefficients& c = medium_.homogeneous_coefficients();
  if (!medium_.homogeneous() || !(c.alpha_nir_per_m > 0)) return R;
  const double alpha = c.alpha_nir_per_m, beta = c.beta_pi_nir_per_msr;
  const double I = LedIntensity_w_sr(1.0), k = ElectronsPerRadiance();
  const double r0 = params_.led_overlap_distance_m, s_r = params_.read_noise_e;
  const double half_cd = 0.5 * params_.demodulation_contrast;
  auto excess = [&](double r) {
    const double dz = I * (1 / core::kPi + beta / (2 * alpha)) * NearFieldOverlap(r, r0) *
                      std::exp(-2 * alpha * r) / (r * r);
    const double dc =
        medium_.BackscatterAlong(core::Vec3::Zero(), core::Vec3::UnitZ(), r, Wavenumber_per_m(), r0)
            .dc;
    return dz - kNoiseFraction * std::sqrt(0.5 * k * I * dc + s_r * s_r) /
                    (std::sqrt(2.0) * k * half_cd);
  };
  if (excess(R) > 0) return R;
  double above = 0, below = R;  // excess(above) > 0 >= excess(below)
  while (below - above > 1e-6 * R) {
    const double mid = 0.5 * (above + below);
    (excess(mid) > 0 ? above : below) = mid;
  }
  return below;
}

double ToFBucketOffset_s(const ToFParameters& params, int k) {
  return k * (params.integration_time_s + params.readout_time_s);
}

double ToFCamera::BucketOffset_s(int k) const { return ToFBucketOffset_s(params_, k); }

std::vector<ExposureWindow> ToFCamera::ExposureWindows() const {
  std::vector<ExposureWindow> windows;
  for (int k = 0; k < 4; ++k) {
    const double begin = BucketOffset_s(k);
    windows.push_back({begin, begin + params_.integration_time_s});
  }
  return windows;
}

std::unique_ptr<SensorWorkspace> ToFCamera::MakeWorkspace() const {
  return std::make_unique<ToFWorkspace>();
}

void ToFCamera::Render(const RenderContext& context, const Exposure& exposure, SensorState*,
                       SensorWorkspace* workspace, SensorFrame* frame) const {
  Render(*context.world, context.scene, *context.poses, context.X_WC, exposure, context.threads,
         &FrameAs<core::ToFFrame>(frame), nullptr, workspace);
}

double ToFCamera::UnambiguousRange_m() const {
  return core::kSpeedOfLight_mps / (2e6 * params_.modulation_mhz);
}

double ToFCamera::Wavenumber_per_m() const {
  return 4 * core::kPi * params_.modulation_mhz * 1e6 / core::kSpeedOfLight_mps;
}

void ToFCamera::TabulateLedPattern() {
  // Over the cosines c of the field of view, from the smallest corner cosine to 1. Hermite errs by
  // h^4 / 384 max|d4I/dc4| with |d4I/dc4| = |m (m - 1) (m - 2) (m - 3)| I0 c^(m - 4): the node
  // spacing h keeps that below 1e-15 I0 (tested).
  const double i0 = params_.led_power_w * (led_exponent_ + 1) / (2 * core::kPi);
  const double m = led_exponent_;
  double cos_lo = 1;
  for (const core::Vec3& d : corner_dir_C_) cos_lo = std::min(cos_lo, d.z());
  const double d4 =
      std::abs(m * (m - 1) * (m - 2) * (m - 3)) * std::max(1.0, std::pow(cos_lo, m - 4));
  const double h_max = std::pow(384e-15 / std::max(d4, 1e-300), 0.25);
  const int nodes = static_cast<int>(std::clamp(std::ceil((1 - cos_lo) / h_max), 16.0, 65536.0));
  led_cos_lo_ = cos_lo < 1 ? cos_lo : 2;  // a degenerate field of view: pow only
  led_cos_step_ = (1 - cos_lo) / nodes;
  led_node_.resize(nodes + 1);
  led_slope_.resize(nodes + 1);
  for (int i = 0; i <= nodes; ++i) {
    const double c = i == nodes ? 1.0 : cos_lo + i * led_cos_step_;
    led_node_[i] = i0 * std::pow(c, m);
    led_slope_[i] = m * led_node_[i] / c;
  }
}

double ToFCamera::LedIntensity_w_sr(double cos_theta) const {
  if (!(cos_theta > 0)) return 0;
  const double i0 = params_.led_power_w * (led_exponent_ + 1) / (2 * core::kPi);
  const double x = (cos_theta - led_cos_lo_) / led_cos_step_;
  const int last = static_cast<int>(led_node_.size()) - 1;
  if (!(x >= 0) || x > last) return i0 * std::pow(cos_theta, led_exponent_);
  // Cubic Hermite on the nodes with the exact slopes I' = m I / cos.
  const HermiteWeights w =
      HermiteWeightsAt(cos_theta - led_cos_lo_, 1 - led_cos_lo_, led_cos_step_, last);
  return w.h00 * led_node_[w.i] + w.h10 * led_slope_[w.i] + w.h01 * led_node_[w.i + 1] +
         w.h11 * led_slope_[w.i + 1];
}

double ToFCamera::ElectronsPerRadiance() const {
  const double f_m = params_.focal_length_mm * 1e-3;
  const double aperture_m = f_m / params_.f_number;
  const double lens_area_m2 = core::kPi * aperture_m * aperture_m / 4;
  const double pitch_m = params_.pixel_pitch_um * 1e-6;
  const double pixel_sr = pitch_m * pitch_m / (f_m * f_m);
  const double photon_J = kPlanck_Js * core::kSpeedOfLight_mps / (params_.led_wavelength_nm * 1e-9);
  return params_.integration_time_s * params_.quantum_efficiency / photon_J * lens_area_m2 *
         pixel_sr;
}

double ToFCamera::MaxRangeAmplitudeBound_e() const {
  const double r = params_.max_range_m;
  const double radiance = LedIntensity_w_sr(1.0) / (core::kPi * r * r) *
                          NearFieldOverlap(r, params_.led_overlap_distance_m);
  return 0.5 * params_.demodulation_contrast * ElectronsPerRadiance() * radiance;
}

void ToFCamera::Render(const scenes::World& world, scenes::RayScene* scene,
                       const scenes::PoseSource& poses, const CameraPoseFn& X_WC,
                       const Exposure& exposure, int threads, core::ToFFrame* out,
                       ToFRenderStats* stats, SensorWorkspace* workspace) const {
  const int W = params_.intrinsics.width, H = params_.intrinsics.height;
  const int n_pix = W * H;
  FrameRenderer R(*this, medium_, world, *scene, corner_dir_C_, centre_dir_C_, corner_led_w_sr_,
                  pixel_electrons_, exposure, threads);
  if (stats != nullptr) R.ray_log = stats->ray_log;

  // Poses and camera at the ends of each bucket's integration.
  std::vector<scenes::WorldPose> pose_b(4), pose_e(4);
  std::vector<Transform> cam_b(4), cam_e(4);
  for (int k = 0; k < 4; ++k) {
    const double tb = exposure.time_s + BucketOffset_s(k);
    pose_b[k] = poses.PoseAt(tb);
    pose_e[k] = poses.PoseAt(tb + params_.integration_time_s);
    cam_b[k] = X_WC(pose_b[k]);
    cam_e[k] = X_WC(pose_e[k]);
  }
  // Buckets in which nothing moves (camera and every actor part still over the integration).
  bool motion_static[4];
  for (int k = 0; k < 4; ++k) {
    motion_static[k] = SameTransform(cam_b[k], cam_e[k]);
    for (std::size_t a = 0; a < pose_b[k].X_WP.size(); ++a) {
      for (std::size_t q = 0; q < pose_b[k].X_WP[a].size(); ++q) {
        motion_static[k] =
            motion_static[k] && SameTransform(pose_b[k].X_WP[a][q], pose_e[k].X_WP[a][q]);
      }
    }
  }
  bool camera_static = true;
  for (int k = 0; k < 4; ++k) {
    camera_static =
        camera_static && SameTransform(cam_b[k], cam_b[0]) && SameTransform(cam_e[k], cam_b[0]);
  }

  // Pixels that may see a moving actor in some bucket: the image rectangle of each moving
  // actor's world box swept over all buckets (grown for the arc of rotations), plus 2 px for
  // lens distortion. Everything is dynamic when the camera moves (buckets 1-3 then predict what
  // they can from bucket 0's corners).
  const bool adaptive = params_.sampling == ToFSampling::kAdaptive;
  std::unique_ptr<SensorWorkspace> local_workspace;
  FrameBuffers& buffers = WorkspaceOr<ToFWorkspace>(workspace, &local_workspace, [&] {
                            return MakeWorkspace();
                          }).buffers;
  std::vector<uint8_t>& dynamic = buffers.dynamic;
  dynamic.assign(n_pix, camera_static ? 0 : 1);
  if (adaptive && camera_static) {
    MarkDynamicPixels(world, pose_b, pose_e, cam_b[0], params_.intrinsics, &dynamic);
  }

  // Light per bucket and pixel (radiance units, mean over the footprint), and the footprint
  // corners of bucket 0 and of the current bucket, in buffers this thread reuses from frame to
  // frame.
  if (params_.samples_per_pixel <= kCachedFootprintRays) {
    const std::size_t rays = static_cast<std::size_t>(n_pix) * params_.samples_per_pixel;
    buffers.footprint_dir.resize(rays);
    buffers.footprint_led.resize(rays);
    buffers.footprint_ready.assign(n_pix, 0);
    R.footprint_dir = buffers.footprint_dir.data();
    R.footprint_led = buffers.footprint_led.data();
    R.footprint_ready = buffers.footprint_ready.data();
  }
  std::vector<Light>* light = buffers.light;  // every pixel is written in every bucket
  for (std::vector<Light>& l : buffers.light) l.resize(n_pix);
  const int CW = W + 1, CH = H + 1, n_corners = CW * CH;
  std::vector<Corner>& corners0 = buffers.corners0;
  std::vector<Corner>& corners = buffers.corners;
  corners0.resize(n_corners);
  corners.resize(n_corners);
  int64_t dynamic_count = 0;
  for (uint8_t d : dynamic) dynamic_count += d;
  // Bucket 0's pixels that are one continuous surface of one rigid part (Smooth's `patch`).
  std::vector<uint8_t>& patch = buffers.patch;
  patch.assign(n_pix, 0);
  std::vector<double>& lamp_amb = buffers.lamp_amb;  // the lamps' share of `amb`, all buckets
  lamp_amb.assign(n_pix, 0);
  // The marked corners in 4 x 4 tiles, tile after tile, so that TraceCorners' batches are
  // compact.
  auto tile_order = [&](const std::vector<uint8_t>& mark) -> const std::vector<int>& {
    std::vector<int>& list = buffers.tiled;
    list.clear();
    for (int ty = 0; ty < CH; ty += 4) {
      for (int tx = 0; tx < CW; tx += 4) {
        for (int j = ty; j < std::min(CH, ty + 4); ++j) {
          for (int i = tx; i < std::min(CW, tx + 4); ++i) {
            if (mark[j * CW + i]) list.push_back(j * CW + i);
          }
        }
      }
    }
    return list;
  };

  // The world at the corners' ray time kCornerTime of bucket k, without motion blur: the corner
  // rays all have that time, so they go as coherent packets through the still scene (1.6x faster
  // than single rays in the blurred one, with the same hits: docs/tof.md step 1). Then the scene
  // is posed blurred over the bucket for everything else.
  scenes::WorldPose corner_pose;
  auto trace_corners_still = [&](int k, const std::vector<int>& list, std::vector<Corner>* into) {
    corner_pose = pose_b[k];
    for (std::size_t a = 0, i = 0; a < corner_pose.X_WP.size(); ++a) {
      for (std::size_t q = 0; q < corner_pose.X_WP[a].size(); ++q, ++i) {
        corner_pose.X_WP[a][q] = R.parts[i].AtCornerTime();
      }
    }
    scene->SetPose(corner_pose);
    R.TraceCorners(list, into);
    scene->SetPose(pose_b[k], &pose_e[k]);
  };

  for (int k = 0; k < 4; ++k) {
    R.camera = BucketMotion(cam_b[k], cam_e[k]);
    R.parts.clear();
    for (std::size_t a = 0; a < world.actors.size(); ++a) {
      for (std::size_t q = 0; q < world.actors[a].parts.size(); ++q) {
        R.parts.emplace_back(pose_b[k].X_WP.at(a).at(q), pose_e[k].X_WP.at(a).at(q));
      }
    }
    // The pixels traced in this bucket; the others keep bucket 0's light (static).
    std::vector<int>& traced = buffers.traced;
    traced.clear();
    if (k == 0 || !adaptive) {
      traced.resize(n_pix);
      for (int p = 0; p < n_pix; ++p) traced[p] = p;
    } else {
      for (int p = 0; p < n_pix; ++p) {
        if (dynamic[p]) {
          traced.push_back(p);
        } else {
          light[k][p] = light[0][p];
        }
      }
    }
    if (traced.empty()) continue;

    if (!adaptive || params_.samples_per_pixel == 1) {
      scene->SetPose(pose_b[k], &pose_e[k]);
      core::ParallelFor(static_cast<int64_t>(traced.size()), 64, threads,
                        [&](int64_t b, int64_t e) {
                          for (int64_t i = b; i < e; ++i) {
                            light[k][traced[i]] = R.Footprint(traced[i], k);
                          }
                        });
      R.primary += static_cast<int64_t>(traced.size()) * params_.samples_per_pixel;
    } else {
      // The corners of the pixels to trace.
      std::vector<uint8_t>& need = buffers.need;
      need.assign(n_corners, 0);
      for (int p : traced) {
        const int u = p % W, v = p / W;
        need[v * CW + u] = need[v * CW + u + 1] = need[(v + 1) * CW + u] =
            need[(v + 1) * CW + u + 1] = 1;
      }
      std::vector<Corner>& bucket_corners = k == 0 ? corners0 : corners;
      if (k == 0) {
        trace_corners_still(k, tile_order(need), &corners0);
      } else {
        PredictCorners(R, corners0, patch, need, &buffers, &corners);
        trace_corners_still(k, tile_order(buffers.trace), &corners);
      }
      // Smooth pixels take the mean of their corners; the others are supersampled.
      std::vector<uint8_t>& smooth = buffers.smooth;
      smooth.assign(n_pix, 1);
      std::vector<double>& sweep = buffers.sweep;  // of the supersampled pixels' corners, px
      sweep.assign(n_pix, 0);
      // Of the smooth pixels the sweep test below reaches: kNoiseFraction sigma_phi |Z|, what it
      // compares with, taken at the first visit (bound_ready).
      std::vector<double>& noise_bound = buffers.noise_bound;
      noise_bound.resize(n_pix);
      std::vector<uint8_t>& bound_ready = buffers.bound_ready;
      bound_ready.assign(n_pix, 0);
      core::ParallelFor(
          static_cast<int64_t>(traced.size()), 64, threads, [&](int64_t b, int64_t e) {
            for (int64_t i = b; i < e; ++i) {
              const int p = traced[i], u = p % W, v = p / W;
              const Corner* c[4] = {&bucket_corners[v * CW + u], &bucket_corners[v * CW + u + 1],
                                    &bucket_corners[(v + 1) * CW + u],
                                    &bucket_corners[(v + 1) * CW + u + 1]};
              bool is_patch = false;
              smooth[p] = R.Smooth(p, c, &is_patch) ? 1 : 0;
              if (k == 0) patch[p] = is_patch ? 1 : 0;
              if (!smooth[p] && !motion_static[k]) {
                for (const Corner* x : c) sweep[p] = std::max(sweep[p], R.SweepFlow(*x));
              }
              Light sum;
              for (const Corner* x : c) sum += x->light;
              light[k][p] = sum * 0.25;
            }
          });
      // Within the bucket an edge moves by +-sweep/2 about where the mid-bucket corners saw it
      // (sweep: the image motion of its corners over the bucket), into pixels whose corners do
      // not see it: a smooth pixel within sweep/2 is supersampled unless the edge's time-averaged
      // share of its area (<= integral over t in [1/2, 1] of sweep (t - 1/2) = sweep / 8) times
      // the spread of the edge's phasors from the pixel's mean stays within the noise bound.
      std::vector<uint8_t>& demote = buffers.demote;
      demote.assign(n_pix, 0);
      if (!motion_static[k]) {
        // The reach of supersampled pixel p: rows and columns within ceil(sweep / 2).
        auto reach = [&](int p) {
          return static_cast<int>(std::ceil(std::min<double>(0.5 * sweep[p], W + H)));
        };
        // The supersampled pixels whose reach covers each row (row_reach[row_first[y] ..
        // row_first[y + 1])), so that rows are tested in parallel, each by one thread.
        std::vector<int>& row_first = buffers.row_first;
        std::vector<int>& row_reach = buffers.row_reach;
        row_first.assign(H + 1, 0);
        for (int p : traced) {
          if (smooth[p] || !(sweep[p] > 0)) continue;
          const int v = p / W, r = reach(p);
          for (int y = std::max(0, v - r); y <= std::min(H - 1, v + r); ++y) ++row_first[y + 1];
        }
        for (int y = 0; y < H; ++y) row_first[y + 1] += row_first[y];
        row_reach.resize(row_first[H]);
        std::vector<int>& row_fill = buffers.row_fill;
        row_fill.assign(row_first.begin(), row_first.end() - 1);
        for (int p : traced) {
          if (smooth[p] || !(sweep[p] > 0)) continue;
          const int v = p / W, r = reach(p);
          for (int y = std::max(0, v - r); y <= std::min(H - 1, v + r); ++y) {
            row_reach[row_fill[y]++] = p;
          }
        }
        core::ParallelFor(H, 4, threads, [&](int64_t b, int64_t e) {
          for (int y = static_cast<int>(b); y < e; ++y) {
            for (int i = row_first[y]; i < row_first[y + 1]; ++i) {
              const int p = row_reach[i], u = p % W, v = p / W, r = reach(p);
              const int q[4] = {v * CW + u, v * CW + u + 1, (v + 1) * CW + u, (v + 1) * CW + u + 1};
              const double share = std::min(1.0, sweep[p] / 8);
              for (int x = std::max(0, u - r); x <= std::min(W - 1, u + r); ++x) {
                const int n = y * W + x;
                if (!smooth[n] || demote[n] || (dynamic[n] == 0 && k > 0)) continue;
                if (!bound_ready[n]) {
                  const double z = Modulus(light[k][n].z);
                  noise_bound[n] = kNoiseFraction * R.PhaseSigma(n, light[k][n], z) * z;
                  bound_ready[n] = 1;
                }
                // share x the largest |z_a - mean| above the bound: one corner above it.
                for (int a : q) {
                  if (AbsAbove(bucket_corners[a].light.z - light[k][n].z, share, noise_bound[n])) {
                    demote[n] = 1;
                    break;
                  }
                }
              }
            }
          }
        });
      }
      std::vector<int>& sampled = buffers.sampled;
      sampled.clear();
      for (int p : traced) {
        if (!smooth[p] || demote[p]) sampled.push_back(p);
      }
      core::ParallelFor(static_cast<int64_t>(sampled.size()), 16, threads,
                        [&](int64_t b, int64_t e) {
                          for (int64_t i = b; i < e; ++i) {
                            light[k][sampled[i]] = R.Footprint(sampled[i], k);
                          }
                        });
      R.edges += static_cast<int64_t>(sampled.size());
      R.primary += static_cast<int64_t>(sampled.size()) * params_.samples_per_pixel;
    }
    if (params_.multipath) {
      core::ParallelFor(static_cast<int64_t>(traced.size()), 64, threads,
                        [&](int64_t b, int64_t e) {
                          for (int64_t i = b; i < e; ++i) {
                            light[k][traced[i]] += R.Multipath(traced[i], k);
                          }
                        });
    }
    // Lamps: unmodulated light, the same in the four buckets (at bucket 0's pose).
    const std::vector<scenes::NirLamp> lamps =
        k == 0 ? scenes::LampsAt(world, pose_b[0]) : std::vector<scenes::NirLamp>{};
    if (!lamps.empty()) {
      core::ParallelFor((n_pix + kPacket - 1) / kPacket, 4, threads, [&](int64_t b, int64_t e) {
        for (int64_t t = b; t < e; ++t) {
          double amb[kPacket];
          const int p0 = static_cast<int>(t) * kPacket, count = std::min(kPacket, n_pix - p0);
          R.LampAmbient(p0, count, corners0, patch, light[0], lamps, amb);
          std::copy(amb, amb + count, lamp_amb.begin() + p0);
        }
      });
    }
  }
  for (int p = 0; p < n_pix; ++p) {
    for (int k = 0; k < 4; ++k) light[k][p].amb += lamp_amb[p];
  }

  // Film: electrons per bucket, noise, saturation, ADC, demodulation.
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
  for (int k = 0; k < 4; ++k) out->bucket_start_s[k] = exposure.time_s + BucketOffset_s(k);
  out->integration_time_s = params_.integration_time_s;
  out->modulation_mhz = params_.modulation_mhz;
  out->unambiguous_range_m = UnambiguousRange_m();
  const double dn_max = std::ldexp(1.0, params_.adc_bits) - 1;
  const double gain = params_.full_well_e / dn_max;
  out->conversion_gain_e_per_dn = gain;

  const double cd_half = 0.5 * params_.demodulation_contrast;
  const double read_var = params_.read_noise_e * params_.read_noise_e;
  const double range_per_rad =
      core::kSpeedOfLight_mps / (4 * core::kPi * params_.modulation_mhz * 1e6);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const uint64_t noise_stream = static_cast<uint64_t>(core::Stream::kSensorNoise);
  core::ParallelFor(n_pix, 256, threads, [&](int64_t b, int64_t e) {
    for (int64_t p = b; p < e; ++p) {
      const int u = static_cast<int>(p % W), v = static_cast<int>(p / W);
      const Vec3& dir = centre_dir_C_[p];
      const double k_pix = pixel_electrons_[p];
      double C[4];
      bool saturated = false;
      for (int k = 0; k < 4; ++k) {
        const Light& l = light[k][p];
        // C_k = (N + N_amb) / 2 + (c_d / 2) Re(Z e^{i k pi / 2}).
        const cd rot = k == 0 ? cd(1, 0) : k == 1 ? cd(0, 1) : k == 2 ? cd(-1, 0) : cd(0, -1);
        double mean = k_pix * (0.5 * (l.n + l.amb) + cd_half * (l.z * rot).real());
        mean = std::max(0.0, mean);
        double electrons = mean;
        if (params_.noise) {
          // Both Box-Muller outputs of one key: the read noise and the shot noise's normal.
          double read, shot;
          core::NormalPairAt(R.Key(noise_stream, p, k, 1), &read, &shot);
          electrons =
              PoissonAt(mean, R.Key(noise_stream, p, k, 0), shot) + params_.read_noise_e * read;
        }
        electrons = std::clamp(electrons, 0.0, params_.full_well_e);
        if (electrons >= params_.full_well_e) saturated = true;
        if (params_.noise) electrons = std::min(dn_max, std::round(electrons / gain)) * gain;
        C[k] = electrons;
        out->bucket_e[k].at(u, v) = static_cast<float>(electrons);
      }
      // Lange 2000: phi = atan2(C3 - C1, C0 - C2), A = |.| / 2, B = mean.
      const double y = C[3] - C[1], x = C[0] - C[2];
      double phi = std::atan2(y, x);
      if (phi < 0) phi += 2 * core::kPi;
      const double A = 0.5 * std::sqrt(x * x + y * y);
      const double B = 0.25 * (C[0] + C[1] + C[2] + C[3]);
      const double snr = std::sqrt(2.0) * A / std::sqrt(std::max(B + read_var, 1e-30));
      out->amplitude_e.at(u, v) = static_cast<float>(A);
      out->offset_e.at(u, v) = static_cast<float>(B);
      out->saturated.at(u, v) = saturated ? 1 : 0;
      const bool valid = !saturated && snr >= params_.min_snr && A > 0;
      if (!valid) {
        out->distance_m.at(u, v) = nan;
        out->depth_m.at(u, v) = nan;
        out->confidence.at(u, v) = 0;
        for (int c = 0; c < 3; ++c) out->points_C.at(u, v, c) = nan;
        continue;
      }
      const double d = range_per_rad * phi;
      out->distance_m.at(u, v) = static_cast<float>(d);
      out->depth_m.at(u, v) = static_cast<float>(d * dir.z());
      out->confidence.at(u, v) = static_cast<float>(snr * snr / (snr * snr + kSnrHalf * kSnrHalf));
      for (int c = 0; c < 3; ++c) out->points_C.at(u, v, c) = static_cast<float>(d * dir[c]);
    }
  });

  if (stats != nullptr) {
    stats->primary_rays = R.primary;
    stats->multipath_rays = R.multipath_count;
    stats->lamp_rays = R.lamp_count;
    stats->rays = stats->primary_rays + stats->multipath_rays + stats->lamp_rays;
    stats->edge_pixels = R.edges;
    stats->dynamic_pixels = adaptive ? dynamic_count : n_pix;
    stats->predicted_corners = R.predicted;
  }
}

}  // namespace tofir::sensors
