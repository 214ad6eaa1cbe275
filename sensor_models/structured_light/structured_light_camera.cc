#include "sensor_models/structured_light/structured_light_camera.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <mutex>
#include <string>

#include "core/error.h"
#include "core/rng.h"
#include "core/threading.h"
#include "sensor_models/camera/ray_tables.h"
#include "sensor_models/ground_truth/ground_truth_camera.h"  // MetresToMillimetres

namespace tofir::sensors {
namespace {

using core::Transform;
using core::Vec3;

// Rays per Embree packet; pixel-centre rays go in 4 x 4 tiles.
constexpr int kPacket = 16;
constexpr int kTile = 4;
// Two samples lie on one smooth surface when they hit the same instance and each lies within
// kPlaneTol_m + kPlaneTolRel * r of the other's tangent plane (r its range): the correlation
// window then sees one surface and reports the disparity at the pixel centre.
constexpr double kPlaneTol_m = 1e-3;
constexpr double kPlaneTolRel = 2e-3;
// Backscatter table spacing for homogeneous media, m (B(r) is smooth beyond the overlap
// distance; linear interpolation errs by < 1e-4 relative there).
constexpr double kBackscatterStep_m = 0.005;
// The largest |N(0, 1)| that core::NormalPairAt returns: sqrt(-2 ln(2^-53)) for u1 = 1 - 2^-53, the
// largest 53-bit core::UniformAt (with a hair of slack for rounding).
const double kMaxNormal = 1.0001 * std::sqrt(106 * std::log(2.0));
// Scan step and margin of valid_depth_bound_m(), m.
constexpr double kBoundStep_m = 1e-3;
constexpr double kBoundMargin_m = 0.01;
// Noise dimensions of the keys.
enum NoiseDim : uint64_t { kDisparity = 0, kLateral = 1 };

// What one pixel ray hit.
struct Sample {
  bool hit = false;
  uint16_t instance = 0;
  int material = -1;
  double r = 0;                // range along the ray, m
  Vec3 dir_W = Vec3::UnitZ();  // unit ray direction
  Vec3 p_W = Vec3::Zero();     // hit point
  Vec3 n_W = Vec3::Zero();     // unit normal turned to face the camera
  double cos_c = 0;            // cosine of the incidence at the camera
};

// The pixel samples kept between frames.
struct StructuredLightWorkspace final : SensorWorkspace {
  std::vector<Sample> centre;  // H x W
};

Sample MakeSample(const scenes::Ray& ray, const scenes::RayHit& h) {
  Sample s;
  s.dir_W = ray.direction_W.cast<double>();
  s.hit = h.Hit();
  if (!s.hit) return s;
  s.instance = h.instance_id;
  s.material = h.material;
  s.r = h.distance_m;
  s.p_W = ray.origin_W.cast<double>() + s.r * s.dir_W;
  s.n_W = h.normal_W.cast<double>().normalized();
  s.cos_c = -s.n_W.dot(s.dir_W);
  if (s.cos_c < 0) {
    s.n_W = -s.n_W;
    s.cos_c = -s.cos_c;
  }
  return s;
}

bool SameSurface(const Sample& a, const Sample& b) {
  if (a.hit != b.hit) return false;
  if (!a.hit) return true;
  if (a.instance != b.instance) return false;
  const Vec3 ab = b.p_W - a.p_W;
  return std::abs(a.n_W.dot(ab)) <= kPlaneTol_m + kPlaneTolRel * a.r &&
         std::abs(b.n_W.dot(ab)) <= kPlaneTol_m + kPlaneTolRel * b.r;
}

// Incidence angle from its cosine, rad.
double Incidence(double cos_theta) { return std::acos(std::clamp(cos_theta, 0.0, 1.0)); }

template <typename T>
void Fit(core::Image<T>* image, int w, int h) {
  if (image->width() != w || image->height() != h || image->channels() != 1) {
    *image = core::Image<T>(w, h);
  }
}

// Separable binary dilation of a W x H mask by a (2 r + 1)^2 box (running counts).
void Dilate(std::vector<uint8_t>* mask, int W, int H, int r) {
  std::vector<uint8_t> tmp(mask->size(), 0);
  for (int v = 0; v < H; ++v) {
    const uint8_t* in = mask->data() + static_cast<std::size_t>(v) * W;
    uint8_t* out = tmp.data() + static_cast<std::size_t>(v) * W;
    int count = 0;
    for (int u = 0; u < std::min(r, W); ++u) count += in[u];
    for (int u = 0; u < W; ++u) {
      if (u + r < W) count += in[u + r];
      if (u - r - 1 >= 0) count -= in[u - r - 1];
      out[u] = count > 0;
    }
  }
  for (int u = 0; u < W; ++u) {
    int count = 0;
    for (int v = 0; v < std::min(r, H); ++v) count += tmp[static_cast<std::size_t>(v) * W + u];
    for (int v = 0; v < H; ++v) {
      if (v + r < H) count += tmp[static_cast<std::size_t>(v + r) * W + u];
      if (v - r - 1 >= 0) count -= tmp[static_cast<std::size_t>(v - r - 1) * W + u];
      (*mask)[static_cast<std::size_t>(v) * W + u] = count > 0;
    }
  }
}

}  // namespace

StructuredLightParameters::StructuredLightParameters() {
  LoadParameters(DefaultSensorPreset("structured_light"), this);
}

StructuredLightParameters StructuredLightParameters::FromPreset(const SensorPreset& preset) {
  return ParametersFromPreset<StructuredLightParameters>(preset, "structured_light");
}

void StructuredLightParameters::Validate() const { CheckParameters(*this); }

StructuredLightCamera::StructuredLightCamera(const StructuredLightParameters& params,
                                             ParticipatingMedium medium)
    : params_(params), medium_(std::move(medium)) {
  params_.Validate();
  centre_dir_C_ = PixelCentreDirections(params_.intrinsics);
  lateral_radius_px_ =
      static_cast<int>(std::ceil(3 * LateralNoise_px(core::DegToRad(params_.max_incidence_deg))));
  // Disparity limits of the valid range (a hair of slack so that b f / z_max itself counts).
  const double bf = BaselineFocal();
  d_min_px_ = bf / params_.valid_range_m[1] * (1 - 1e-12);
  d_max_px_ = bf / params_.valid_range_m[0] * (1 + 1e-12);
  // A quantised disparity d_q = step round(d' / step) >= d_min needs d' >= d_min - step / 2, and
  // d' <= b f / z + n_max sigma_d(z, theta_max) (sigma_d grows with the incidence). The scan
  // covers every depth out to max_range_m, so it holds however sigma_d varies with z; b f / z
  // changes by ~2 px/m near 4 m, far more than what the 1 mm grid can miss.
  const double n_max = params_.noise ? kMaxNormal : 0.0;
  const double theta_max = core::DegToRad(params_.max_incidence_deg);
  const double d_lowest = d_min_px_ - params_.disparity_step_px / 2;
  double last_possible = params_.valid_range_m[1];
  for (double z = params_.valid_range_m[1]; z <= params_.max_range_m; z += kBoundStep_m) {
    if (bf / z + n_max * DisparityNoise_px(z, theta_max) >= d_lowest) last_possible = z;
  }
  valid_depth_bound_m_ = std::min(params_.max_range_m, last_possible + kBoundMargin_m);
  // Homogeneous media: B(r) depends on the range only; tabulate the closed form.
  if (!medium_.empty() && medium_.homogeneous()) {
    backscatter_step_m_ = kBackscatterStep_m;
    const int n = static_cast<int>(std::ceil(params_.max_range_m / backscatter_step_m_)) + 2;
    backscatter_table_.resize(n);
    for (int i = 0; i < n; ++i) {
      backscatter_table_[i] =
          i == 0 ? 0.0
                 : medium_
                       .BackscatterAlong(Vec3::Zero(), Vec3::UnitX(), i * backscatter_step_m_, 0.0,
                                         params_.overlap_distance_m)
                       .dc;
    }
  }
}

double StructuredLightCamera::AxialNoise_m(double z_m, double theta_rad) const {
  const auto& c = params_.axial_noise_coeffs;
  const double theta = std::min(theta_rad, core::DegToRad(params_.max_incidence_deg));
  const double g = theta / (core::kPi / 2 - theta);
  return c[0] + c[1] * (z_m - c[2]) * (z_m - c[2]) +
         params_.axial_noise_angle_coeff / std::sqrt(z_m) * g * g;
}

double StructuredLightCamera::LateralNoise_px(double theta_rad) const {
  const double theta = std::min(theta_rad, core::DegToRad(params_.max_incidence_deg));
  return params_.lateral_noise_coeffs_px[0] +
         params_.lateral_noise_coeffs_px[1] * theta / (core::kPi / 2 - theta);
}

double StructuredLightCamera::DisparityNoise_px(double z_m, double theta_rad) const {
  const double sigma_z = AxialNoise_m(z_m, theta_rad);
  // The depth step at z: |dz/dd| step = z^2 step / (b f); uniform quantisation adds dz^2 / 12.
  const double bf = BaselineFocal();
  const double dz = z_m * z_m * params_.disparity_step_px / bf;
  const double var = sigma_z * sigma_z - dz * dz / 12;
  return var > 0 ? std::sqrt(var) * bf / (z_m * z_m) : 0.0;
}

double StructuredLightCamera::HomogeneousBackscatter(double range_m) const {
  if (backscatter_table_.empty()) return 0.0;
  const double x = std::max(0.0, range_m) / backscatter_step_m_;
  const std::size_t i = std::min(static_cast<std::size_t>(x), backscatter_table_.size() - 2);
  const double f = std::min(1.0, x - static_cast<double>(i));
  return backscatter_table_[i] + f * (backscatter_table_[i + 1] - backscatter_table_[i]);
}

std::unique_ptr<SensorWorkspace> StructuredLightCamera::MakeWorkspace() const {
  return std::make_unique<StructuredLightWorkspace>();
}

void StructuredLightCamera::Render(const RenderContext& context, const Exposure& exposure,
                                   SensorState*, SensorWorkspace* workspace,
                                   SensorFrame* frame) const {
  Render(*context.world, context.scene, *context.poses, context.X_WC, exposure, context.threads,
         &FrameAs<core::StructuredLightFrame>(frame), nullptr, nullptr, workspace);
}

void StructuredLightCamera::Render(const scenes::World& world, scenes::RayScene* scene,
                                   const scenes::PoseSource& poses, const CameraPoseFn& X_WC_fn,
                                   const Exposure& exposure, int threads,
                                   core::StructuredLightFrame* out,
                                   StructuredLightRenderStats* stats,
                                   StructuredLightDiagnostics* diagnostics,
                                   SensorWorkspace* workspace) const {
  std::unique_ptr<SensorWorkspace> local_workspace;
  std::vector<Sample>& centre_buffer =
      WorkspaceOr<StructuredLightWorkspace>(workspace, &local_workspace, [&] {
        return MakeWorkspace();
      }).centre;
  const StructuredLightParameters& P = params_;
  const int W = P.intrinsics.width, H = P.intrinsics.height;
  const std::size_t n_pix = static_cast<std::size_t>(W) * H;
  const double bf = BaselineFocal();
  std::vector<scenes::Ray>* const ray_log = stats != nullptr ? stats->ray_log : nullptr;
  std::mutex log_mutex;
  auto log_rays = [&](const scenes::Ray* rays, int count) {
    if (ray_log == nullptr) return;
    const std::lock_guard<std::mutex> lock(log_mutex);
    ray_log->insert(ray_log->end(), rays, rays + count);
  };

  // The scene at the frame time; camera and projector in the world.
  const scenes::WorldPose pose = poses.PoseAt(exposure.time_s);
  scene->SetPose(pose);
  const Transform X_WC = X_WC_fn(pose);
  const Transform X_CW = X_WC.inverse();
  const Vec3 o_W = X_WC.translation();
  const Vec3 projector_W = X_WC * Vec3(P.baseline_m, 0, 0);
  std::vector<double> reflectance;
  for (const scenes::Material& m : world.materials.all()) reflectance.push_back(m.reflectance_nir);

  auto make_ray = [&](const Vec3& dir_C) {
    scenes::Ray r;
    r.origin_W = o_W.cast<float>();
    r.direction_W = (X_WC.linear() * dir_C).normalized().cast<float>();
    r.t_near = 0;
    r.t_far = static_cast<float>(P.max_range_m);
    r.time = 0;
    return r;
  };
  const uint64_t frame = static_cast<uint64_t>(exposure.frame_index);
  auto key = [&](core::Stream stream, uint64_t pixel, uint64_t dim) {
    return core::HashKey(
        {exposure.seed, static_cast<uint64_t>(stream), frame, exposure.sensor_id, pixel, 0, dim});
  };
  std::atomic<int64_t> n_lateral{0}, n_shadow{0};

  // 1. Pixel-centre rays in 4 x 4 tiles (one packet each), every pixel written. The samples
  // (34 MB at 640 x 480) stay allocated in the workspace between frames: fresh pages would
  // cost a page fault each on every frame.
  centre_buffer.resize(n_pix);
  std::vector<Sample>& centre = centre_buffer;
  const int tiles_x = (W + kTile - 1) / kTile, tiles_y = (H + kTile - 1) / kTile;
  core::ParallelFor(static_cast<int64_t>(tiles_x) * tiles_y, 16, threads,
                    [&](int64_t b, int64_t e) {
                      scenes::Ray rays[kPacket];
                      scenes::RayHit hits[kPacket];
                      std::size_t index[kPacket];
                      for (int64_t t = b; t < e; ++t) {
                        const int tx = static_cast<int>(t % tiles_x);
                        const int ty = static_cast<int>(t / tiles_x);
                        int count = 0;
                        for (int v = ty * kTile; v < std::min(H, ty * kTile + kTile); ++v) {
                          for (int u = tx * kTile; u < std::min(W, tx * kTile + kTile); ++u) {
                            index[count] = static_cast<std::size_t>(v) * W + u;
                            rays[count] = make_ray(centre_dir_C_[index[count]]);
                            ++count;
                          }
                        }
                        scene->Intersect16(rays, count, hits);
                        log_rays(rays, count);
                        for (int k = 0; k < count; ++k) {
                          centre[index[k]] = MakeSample(rays[k], hits[k]);
                        }
                      }
                    });

  // A sample at a z-depth beyond valid_depth_bound_m() (or without a return) cannot give a
  // valid depth, whatever its noise and tests.
  const double z_bound = valid_depth_bound_m_;
  auto can_be_valid = [&](const Sample& s) { return s.hit && (X_CW * s.p_W).z() <= z_bound; };

  // 2. Lateral noise: the sample point of a pixel moves by sigma_L N(0, I) px (clamped to the
  // lateral radius R). Only where the shifted point can reach another surface does it change
  // the result, so shifted rays are traced for pixels within R + 1 px of a depth edge between
  // neighbouring centre samples; elsewhere the centre sample stands. Of those, a pixel whose
  // centre cannot be valid needs its shifted ray only near an edge with a side that can be
  // valid: near edges between samples beyond the depth bound every surface it can move onto
  // lies beyond it too, and the pixel is invalid whichever sample wins. (Both rules take the
  // centre samples to resolve every surface; a surface between them that no centre ray hits
  // is missed alike.)
  // Shifted samples replace the centre sample in place (each pixel reads only its own centre
  // once the edge maps are built).
  // A shifted ray ends at the depth bound: when it finds nothing nearer and the centre sample
  // cannot be valid either, the pixel is invalid whichever sample wins and the centre stands;
  // when the centre can be valid, the ray is traced again to max_range_m so that the choice is
  // exactly that of a full-range ray.
  std::vector<Sample>& chosen = centre;
  const int R = lateral_radius_px_;
  if (P.noise && R > 0) {
    std::vector<uint8_t> possible(n_pix);  // can_be_valid of the centre sample
    core::ParallelFor(static_cast<int64_t>(n_pix), 4096, threads, [&](int64_t b, int64_t e) {
      for (int64_t p = b; p < e; ++p) possible[p] = can_be_valid(centre[p]);
    });
    // Edges to the right (bit 0) and below (bit 1) of each pixel; bit 2 (right) and 3 (below)
    // when the edge has a side that can be valid.
    std::vector<uint8_t> edge(n_pix, 0);
    core::ParallelFor(H, 8, threads, [&](int64_t b, int64_t e) {
      for (int64_t v = b; v < e; ++v) {
        for (int u = 0; u < W; ++u) {
          const std::size_t p = static_cast<std::size_t>(v) * W + u;
          if (u + 1 < W && !SameSurface(centre[p], centre[p + 1])) {
            edge[p] |= (possible[p] || possible[p + 1]) ? 5 : 1;
          }
          if (v + 1 < H && !SameSurface(centre[p], centre[p + W])) {
            edge[p] |= (possible[p] || possible[p + W]) ? 10 : 2;
          }
        }
      }
    });
    // Pixels on an edge (any, and with a possible side), then dilated.
    std::vector<uint8_t> near_edge(n_pix, 0), near_possible(n_pix, 0);
    core::ParallelFor(H, 8, threads, [&](int64_t b, int64_t e) {
      for (int64_t v = b; v < e; ++v) {
        for (int u = 0; u < W; ++u) {
          const std::size_t p = static_cast<std::size_t>(v) * W + u;
          const int left = u > 0 ? edge[p - 1] : 0, up = v > 0 ? edge[p - W] : 0;
          const int bits = edge[p] | (left & 5) | (up & 10);
          near_edge[p] = (bits & 3) != 0;
          near_possible[p] = (bits & 12) != 0;
        }
      }
    });
    Dilate(&near_edge, W, H, R + 1);
    Dilate(&near_possible, W, H, R + 1);
    // The pixels that get a shifted ray.
    for (std::size_t p = 0; p < n_pix; ++p) {
      near_edge[p] = near_possible[p] || (near_edge[p] && possible[p]);
    }
    core::ParallelFor(H, 4, threads, [&](int64_t b, int64_t e) {
      const float max_range = static_cast<float>(P.max_range_m);
      scenes::Ray rays[kPacket], full[kPacket];
      scenes::RayHit hits[kPacket], full_hits[kPacket];
      std::size_t index[kPacket], full_index[kPacket];
      int n_full = 0;
      auto flush_full = [&] {
        scene->Intersect16(full, n_full, full_hits);
        log_rays(full, n_full);
        for (int k = 0; k < n_full; ++k) {
          const Sample s = MakeSample(full[k], full_hits[k]);
          if (!SameSurface(centre[full_index[k]], s)) centre[full_index[k]] = s;
        }
        n_lateral += n_full;
        n_full = 0;
      };
      for (int64_t v = b; v < e; ++v) {
        int count = 0;
        auto flush = [&] {
          // Consecutive near-edge pixels of a row, shifted by at most R px: a coherent packet.
          scene->Intersect16(rays, count, hits);
          log_rays(rays, count);
          for (int k = 0; k < count; ++k) {
            const Sample s = MakeSample(rays[k], hits[k]);
            Sample& c = centre[index[k]];
            if (!s.hit && rays[k].t_far < max_range) {
              // Nothing before the depth bound: only a centre that can be valid needs the rest.
              if (possible[index[k]]) {
                full[n_full] = rays[k];
                full[n_full].t_far = max_range;
                full_index[n_full++] = index[k];
                if (n_full == kPacket) flush_full();
              }
              continue;
            }
            if (!SameSurface(c, s)) c = s;
          }
          n_lateral += count;
          count = 0;
        };
        for (int u = 0; u < W; ++u) {
          const std::size_t p = static_cast<std::size_t>(v) * W + u;
          if (!near_edge[p]) continue;
          const Sample& c = centre[p];
          const double sigma = LateralNoise_px(c.hit ? Incidence(c.cos_c) : 0.0);
          double du, dv;
          core::NormalPairAt(key(core::Stream::kPixelSamples, p, kLateral), &du, &dv);
          du *= sigma;
          dv *= sigma;
          const double len = std::hypot(du, dv);
          if (len > R) {
            du *= R / len;
            dv *= R / len;
          }
          const Vec3 dir_C = P.intrinsics.RayDirection(core::Vec2(u + du, v + dv));
          index[count] = p;
          rays[count] = make_ray(dir_C);
          rays[count].t_far = static_cast<float>(std::min(P.max_range_m, z_bound / dir_C.z()));
          if (++count == kPacket) flush();
        }
        if (count > 0) flush();
        if (n_full > 0) flush_full();
      }
    });
  }

  // 3. Per pixel, without rays: self-shadow and grazing tests, pattern contrast, disparity with
  // noise and quantisation, range limits. The shadow ray (step 4) is traced only for the pixels
  // that pass them all: it can only take a depth away.
  out->frame_index = exposure.frame_index;
  out->time_s = exposure.time_s;
  out->baseline_m = P.baseline_m;
  out->focal_px = P.intrinsics.fx;
  out->disparity_step_px = P.disparity_step_px;
  out->valid_range_m[0] = P.valid_range_m[0];
  out->valid_range_m[1] = P.valid_range_m[1];
  Fit(&out->depth_m, W, H);
  Fit(&out->disparity_px, W, H);
  Fit(&out->valid, W, H);
  std::vector<uint8_t> reason(n_pix, static_cast<uint8_t>(DepthInvalid::kValid));
  std::vector<float> contrast(n_pix, 0.0f);
  const double cos_max = std::cos(core::DegToRad(P.max_incidence_deg));
  const bool clear = medium_.empty();
  const double step = P.disparity_step_px;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  core::ParallelFor(static_cast<int64_t>(n_pix), 1024, threads, [&](int64_t b, int64_t e) {
    for (int64_t i = b; i < e; ++i) {
      const std::size_t p = static_cast<std::size_t>(i);
      const Sample& s = chosen[p];
      out->depth_m.values()[p] = nan;
      out->disparity_px.values()[p] = nan;
      out->valid.values()[p] = 0;
      if (!s.hit) {
        reason[p] = static_cast<uint8_t>(DepthInvalid::kNoReturn);
        continue;
      }
      contrast[p] = 1.0f;
      // The surface faces the camera; the projector must light that same side.
      const Vec3 to_projector = projector_W - s.p_W;
      const double r_p = to_projector.norm();
      const Vec3 l = to_projector / r_p;
      const double cos_p = s.n_W.dot(l);
      if (cos_p <= 0) {
        reason[p] = static_cast<uint8_t>(DepthInvalid::kShadow);
        continue;
      }
      if (s.cos_c < cos_max || cos_p < cos_max) {
        reason[p] = static_cast<uint8_t>(DepthInvalid::kGrazing);
        continue;
      }
      if (!clear) {
        // C = S / (S + B) per unit projector intensity (header comment).
        const double tau_c = medium_.OpticalDepth(o_W, s.dir_W, 0.0, s.r);
        const double tau_p = medium_.OpticalDepth(s.p_W, l, 0.0, r_p);
        const double S =
            reflectance[s.material] / core::kPi * cos_p * std::exp(-tau_c - tau_p) / (r_p * r_p);
        const double B =
            medium_.homogeneous()
                ? HomogeneousBackscatter(s.r)
                : medium_.BackscatterAlong(o_W, s.dir_W, s.r, 0.0, P.overlap_distance_m, 1e-4).dc;
        const double C = S + B > 0 ? S / (S + B) : 0.0;
        contrast[p] = static_cast<float>(C);
        if (C < P.contrast_threshold) {
          reason[p] = static_cast<uint8_t>(DepthInvalid::kLowContrast);
          continue;
        }
      }
      // d = b f / z from the true z-depth; noise in disparity space; 1/8 px steps.
      const double z = (X_CW * s.p_W).z();
      double d = bf / z;
      if (P.noise) {
        double n1, n2;
        core::NormalPairAt(key(core::Stream::kSensorNoise, p, kDisparity), &n1, &n2);
        d += DisparityNoise_px(z, Incidence(s.cos_c)) * n1;
      }
      const double d_q = step * std::round(d / step);
      if (d_q < d_min_px_ || d_q > d_max_px_) {
        reason[p] = static_cast<uint8_t>(DepthInvalid::kOutOfRange);
        continue;
      }
      out->disparity_px.values()[p] = static_cast<float>(d_q);
      out->depth_m.values()[p] = static_cast<float>(bf / d_q);
      out->valid.values()[p] = 1;
    }
  });

  // 4. Shadow rays to the projector (any hit blocks the pattern) for the pixels still valid.
  core::ParallelFor(H, 4, threads, [&](int64_t b, int64_t e) {
    scenes::Ray rays[kPacket];
    bool blocked[kPacket];
    std::size_t index[kPacket];
    for (int64_t v = b; v < e; ++v) {
      int count = 0;
      auto flush = [&] {
        // Neighbouring pixels' shadow rays, converging on the projector, in one packet.
        scene->Occluded16(rays, count, blocked);
        log_rays(rays, count);
        for (int k = 0; k < count; ++k) {
          if (!blocked[k]) continue;
          const std::size_t p = index[k];
          reason[p] = static_cast<uint8_t>(DepthInvalid::kShadow);
          out->depth_m.values()[p] = nan;
          out->disparity_px.values()[p] = nan;
          out->valid.values()[p] = 0;
        }
        n_shadow += count;
        count = 0;
      };
      for (int u = 0; u < W; ++u) {
        const std::size_t p = static_cast<std::size_t>(v) * W + u;
        if (reason[p] != static_cast<uint8_t>(DepthInvalid::kValid)) continue;
        const Sample& s = chosen[p];
        const double eps = 1e-4 * std::max(1.0, s.r);
        const Vec3 origin = s.p_W + eps * s.n_W;
        scenes::Ray& ray = rays[count];
        ray.origin_W = origin.cast<float>();
        ray.direction_W = (projector_W - origin).normalized().cast<float>();
        ray.t_near = 0;
        ray.t_far = static_cast<float>((projector_W - origin).norm());
        ray.time = 0;
        index[count++] = p;
        if (count == kPacket) flush();
      }
      if (count > 0) flush();
    }
  });

  if (stats != nullptr) {
    *stats = StructuredLightRenderStats{};
    stats->ray_log = ray_log;
    stats->primary_rays = static_cast<int64_t>(n_pix);
    stats->lateral_rays = n_lateral;
    stats->shadow_rays = n_shadow;
    stats->rays = stats->primary_rays + stats->lateral_rays + stats->shadow_rays;
    for (uint8_t r : reason) ++stats->pixels_by_reason[r];
  }
  if (diagnostics != nullptr) {
    Fit(&diagnostics->reason, W, H);
    Fit(&diagnostics->contrast, W, H);
    std::copy(reason.begin(), reason.end(), diagnostics->reason.values().begin());
    std::copy(contrast.begin(), contrast.end(), diagnostics->contrast.values().begin());
  }
}

core::ImageU16 StructuredLightDepthMillimetres(const core::StructuredLightFrame& frame) {
  return MetresToMillimetres(frame.depth_m);
}

}  // namespace tofir::sensors
