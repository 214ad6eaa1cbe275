#include "sensor_models/thermal/thermal_camera.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/rng.h"
#include "core/threading.h"
#include "sensor_models/camera/ray_tables.h"
#include "sensor_models/thermal/surface_temperature.h"

namespace tofir::sensors {
namespace {

using core::Transform;
using core::Vec3;

// Rays per Embree packet.
constexpr int kPacket = 16;
// Adaptive sampling (docs/thermal.md "Adaptive sampling rule and tolerance"), all bounds in
// radiance units against N = NETD dL/dT(30 C). Per pixel, with span = the spread of the four
// corners' radiance, h = their largest distance and tau the largest corner transmittance:
//  * mirror-like materials (specularity > 0, emissivity < 1) depend on the normal, so a corner on
//    one needs all four on that instance and material, on a flat mesh, normals within
//    acos(0.995) = 5.7 deg and every corner within kPlaneTol_m + kPlaneTolRel * r of the first
//    corner's tangent plane. A curved mirror (a mesh with shading normals: the duct, pipes)
//    always takes rays: it minifies its image by M = 1 + 2 r / (R cos) (10-200 for the duct),
//    so its corners' mirror rays land M times further apart than a flat mirror's, and what lies
//    between them (texture, a person 1 px wide in a pipe) escapes every corner bound;
//  * span rule: the footprint radiance lies within [lo - d, hi + d] of the corners' (no feature
//    between the corners, the assumption of every corner rule) with d = tau * A_m * B(h) the
//    overshoot of the surface temperature texture, A_m = eps variation dL/dT(base + variation)
//    the material's texture amplitude and B(h) = sum_o min(R_o, h^2 C_o / 6) (a function
//    exceeds its corner values by <= h^2 |f''| / 8 and its corner mean misses its footprint mean
//    by <= h^2 |f''| / 6), with C_o and R_o the largest |second derivative| along any direction
//    and the range of octave o's term w_o n_o: in general <= 36 w_o / lambda_o^2 and 2 w_o
//    (value noise with a quintic fade), and where that fails on one part of one surface those
//    of the lattice cells the corners' box (padded by off) touches, from their actual values
//    (TemperatureNoiseBounds, typically a third of the worst case). Both means lie in that
//    range, so they differ by <= span + d: smooth when span + d <= kSpanShare N, whatever the
//    instances and materials (a continuous surface split into parts, a far wall in mist);
//  * on one non-mirror surface the texture alone bounds the corner-mean error: smooth when
//    tau A_m (B(h) + |grad n| off / 2) <= kTextureNetdShare N (the corner mean of the bilinear
//    patch below, and the patch's offset from the surface), or when k h <= 1 and
//    span k h / 12 <= kSmoothError N
//    (a sinusoid of the finest wavenumber k: the corner mean misses by <= span k h / 12);
//  * otherwise a pixel on one part of one non-mirror surface is supersampled without rays, its
//    strata on the bilinear patch of the corner points shaded directly, when tau A_m |grad n|
//    off / 2 <= kTextureNetdShare N (|grad n| bounded as C_o), off the largest distance of a
//    corner from another corner's tangent plane: a surface that bends once (or evenly) between
//    the corners leaves their chords by <= off / 2, and the texture moves by at most that bound;
//  * failing that (one part of one non-mirror surface), five more rays (centre, edge midpoints)
//    split it into four squares, each classified as a pixel; a square that needs rays traces
//    the strata that fall in it (the reference's own rays); not tried (rays) where they would
//    not pay (kHopelessQuarters);
//  * edge pixels trace the 16 strata; a sample on a flat mirror-like patch that at least three
//    corners see (same instance, material and plane) takes the mean of their mirror radiance
//    instead of a mirror ray when tau (1 - eps) s times their spread is <= kSpanShare N (the
//    same no-feature assumption for the mirror image; three corners so that it interpolates).
constexpr double kNormalDot = 0.995;
constexpr double kPlaneTol_m = 1e-3;
constexpr double kPlaneTolRel = 1e-3;
constexpr double kSmoothError = 0.1;
constexpr double kTextureNetdShare = 0.25;
constexpr double kSpanShare = 0.25;

// Quarters are not tried where the pixel's patch error exceeds this many times its limit and the
// texture bound of a half-size footprint its limit too (at most one quarter of four then passes,
// ~20 rays against 16 traced whole; cost only, both paths stay within the tolerance).
constexpr double kHopelessQuarters = 8;
// Added to the padding of a footprint's box for the noise bounds: more than the float rounding
// of hit points within the camera's range.
constexpr double kBoxRounding_m = 1e-4;
constexpr double kFinestWavenumber_per_m =
    2 * core::kPi * (1 << (kTemperatureNoiseOctaves - 1)) / kTemperatureNoiseWavelength_m;
// B(h) of the rule above for these bounds of the normalised temperature noise: the bound on the
// corner-mean error (and on the overshoot of the corner values) over a footprint of diameter h,
// per octave the smaller of its range and h^2 |n_o''| / 6.
double TextureBound(double h, const NoiseBounds& noise) {
  double bound = 0;
  for (int o = 0; o < kTemperatureNoiseOctaves; ++o) {
    bound += std::min(noise.range[o], h * h * noise.curvature_per_m2[o] / 6);
  }
  return bound;
}
// Mirror reflections traced at most this deep; beyond, the surroundings at air temperature.
constexpr int kMaxBounces = 3;
// The NETD is specified at 30 C; the non-uniformity correction (NUC) is referenced there too,
// so the residual gain pattern vanishes for a 30 C scene.
constexpr double kReference_K = 303.15;
// Relative mode AGC: the 1 % and 99 % points of the raw counts map to 10 % and 90 % of the
// output range; the span never falls below the counts of 2 K at 30 C (a uniform scene is not
// stretched into pure noise).
constexpr double kAgcLowQuantile = 0.01, kAgcHighQuantile = 0.99;
constexpr double kAgcOutLow = 0.1, kAgcOutHigh = 0.9;
constexpr double kAgcMinSpan_K = 2.0;
// Keys: the fixed pattern uses this in place of the frame index (it never changes), and the
// noise dimensions below.
constexpr uint64_t kFixedPatternFrame = ~0ull;
enum NoiseDim : uint64_t { kTemporal = 0, kPixel = 1, kRow = 3, kCol = 4 };

// The stratum jitter of one frame: At(pixel, sample) gives the two uniforms
// core::UniformAt({frame key..., pixel, sample, 0 or 1}) (the same numbers), with the frame key
// folded once (core::KeyHash) and each sample and dimension index mixed once.
class StratumJitter {
 public:
  StratumJitter(std::initializer_list<uint64_t> frame_key, int samples)
      : prefix_(frame_key), dim_{core::Mix64(0), core::Mix64(1)} {
    for (int s = 0; s < samples; ++s) sample_.push_back(core::Mix64(static_cast<uint64_t>(s)));
  }
  void At(int64_t pixel, int sample, double* u0, double* u1) const {
    const core::KeyHash h = prefix_.Then(static_cast<uint64_t>(pixel)).ThenMixed(sample_[sample]);
    *u0 = h.ThenMixed(dim_[0]).Uniform();
    *u1 = h.ThenMixed(dim_[1]).Uniform();
  }

 private:
  core::KeyHash prefix_;
  uint64_t dim_[2];
  std::vector<uint64_t> sample_;
};

// What the adaptive rule compares at a footprint corner, and its radiance.
struct Corner {
  bool hit = false;
  uint16_t instance = 0;
  int material = -1;
  int actor = -1, part = -1;
  int static_index = -1;
  uint32_t primitive = 0;  // the triangle hit
  int64_t mirror = -1;     // what the first mirror ray hit (see Shader::MirrorId); -1: none traced
  Vec3 p_W = Vec3::Zero();
  core::Vec3f n_W = core::Vec3f::Zero();   // geometric normal
  core::Vec3f ns_W = core::Vec3f::Zero();  // shading normal (the mirror direction)
  double r = 0;
  double tau = 1;              // medium transmittance from the camera
  double mirror_radiance = 0;  // L_mirror of the mirror ray (when mirror >= 0)
  double radiance = 0;
  // On a mesh with shading normals (a smooth surface, scenes/world/mesh.h) rather than a flat one.
  bool Curved() const { return ns_W != n_W; }
};

// One frame's shading: materials, temperatures and the posed camera.
struct Shader {
  Shader(const ThermalParameters& P_, const ParticipatingMedium& medium_,
         const PlanckTable& planck_, const scenes::World& world_, const scenes::RayScene& scene_,
         const scenes::WorldPose& pose, const Transform& X_WC_)
      : P(P_),
        medium(medium_),
        planck(planck_),
        scene(scene_),
        temps(world_),
        X_WC(X_WC_),
        L_air(planck_.Radiance(world_.air_temperature_K)) {
    for (int i = 0; i < world_.materials.size(); ++i) {
      const scenes::Material& m = world_.materials[i];
      emissivity.push_back(m.emissivity);
      specularity.push_back(m.specularity_lwir);
      // dL/dT rises with T over the camera's range, so its largest value is at the warmest.
      texture_amplitude.push_back(m.emissivity * m.variation_K *
                                  planck_.Derivative(temps.Base_K(i) + m.variation_K));
    }
    X_PW.resize(world_.actors.size());
    for (std::size_t a = 0; a < world_.actors.size(); ++a) {
      for (std::size_t p = 0; p < world_.actors[a].parts.size(); ++p) {
        X_PW[a].push_back(pose.X_WP.at(a).at(p).inverse());
      }
    }
  }

  const ThermalParameters& P;
  const ParticipatingMedium& medium;
  const PlanckTable& planck;
  const scenes::RayScene& scene;
  SurfaceTemperatures temps;
  Transform X_WC;
  double L_air;  // surroundings and medium at air temperature, W m^-2 sr^-1
  std::vector<double> emissivity, specularity;  // [material]
  // [material]: eps variation_K max dL/dT, the radiance amplitude of the temperature texture
  std::vector<double> texture_amplitude;
  std::vector<std::vector<Transform>> X_PW;  // [actor][part]: world -> part frame
  mutable std::atomic<int64_t> primary{0}, mirror_rays{0}, edges{0}, textured{0}, refined{0};
  std::vector<scenes::Ray>* ray_log = nullptr;  // ThermalRenderStats::ray_log
  mutable std::mutex log_mutex;

  void Log(const scenes::Ray* rays, int count) const {
    if (ray_log == nullptr) return;
    const std::lock_guard<std::mutex> lock(log_mutex);
    ray_log->insert(ray_log->end(), rays, rays + count);
  }

  scenes::Ray MakeRay(const Vec3& dir_C) const {
    scenes::Ray r;
    r.origin_W = X_WC.translation().cast<float>();
    r.direction_W = (X_WC.linear() * dir_C).normalized().cast<float>();
    r.t_near = 0;
    r.t_far = static_cast<float>(P.max_range_m);
    return r;
  }

  // An id of what a mirror ray hit, for the adaptive rule: -2 nothing, else instance and material.
  static int64_t MirrorId(const scenes::RayHit& h) {
    return h.Hit() ? (static_cast<int64_t>(h.instance_id) << 32) | h.material : -2;
  }

  bool IsMirror(int material) const {
    return specularity[material] > 0 && emissivity[material] < 1;
  }

  // The radiance arriving along `ray` from its hit `h` (docs/references.md):
  //   tau [eps L(T_s) + (1 - eps) (s L_mirror + (1 - s) L_air)] + (1 - tau) L_air.
  // With `mirror_estimate`, a mirror-like hit takes that L_mirror instead of tracing its mirror
  // ray. `detail` (when not null) receives tau and, when traced, the first mirror ray's MirrorId
  // and L_mirror (mirror -1 when none is traced).
  struct Detail {
    double tau = 1;
    int64_t mirror = -1;
    double mirror_radiance = 0;
  };
  double Radiance(const scenes::Ray& ray, const scenes::RayHit& h, int depth,
                  Detail* detail = nullptr, const double* mirror_estimate = nullptr) const {
    const Vec3 o = ray.origin_W.cast<double>(), d = ray.direction_W.cast<double>();
    const double end = h.Hit() ? static_cast<double>(h.distance_m) : P.max_range_m;
    const double tau = medium.empty() ? 1.0 : medium.Transmittance(o, d, 0.0, end, Band::kLwir);
    if (detail != nullptr) *detail = Detail{tau, -1, 0};
    double surface = L_air;  // a miss sees the surroundings
    if (h.Hit()) {
      const Vec3 p_W = o + static_cast<double>(h.distance_m) * d;
      const Vec3 p_obj = h.actor >= 0 ? Vec3(X_PW[h.actor][h.part] * p_W) : p_W;
      const double eps = emissivity[h.material], s = specularity[h.material];
      double reflected = L_air;
      if (IsMirror(h.material) && depth < kMaxBounces) {
        double L_mirror = 0;
        if (mirror_estimate != nullptr) {
          L_mirror = *mirror_estimate;
        } else {
          // The mirror direction about the shading normal (whose sign does not matter), or about
          // the geometric one where that would leave below the surface (incidence more grazing
          // than the shading normal's tilt); n turned to the side the ray came from (inside a
          // tube too) for that test and the origin's offset.
          Vec3 n = h.normal_W.cast<double>();
          if (n.dot(d) > 0) n = -n;
          const Vec3 n_s = h.shading_normal_W.cast<double>();
          Vec3 r = d - 2 * d.dot(n_s) * n_s;
          if (r.dot(n) <= 0) r = d - 2 * d.dot(n) * n;
          scenes::Ray m;
          m.origin_W = (p_W + 1e-4 * std::max(1.0, end) * n).cast<float>();
          m.direction_W = r.normalized().cast<float>();
          m.t_far = static_cast<float>(P.max_range_m);
          m.time = ray.time;
          const scenes::RayHit hm = scene.Intersect(m);
          Log(&m, 1);
          ++mirror_rays;
          L_mirror = Radiance(m, hm, depth + 1);
          if (detail != nullptr) {
            detail->mirror = MirrorId(hm);
            detail->mirror_radiance = L_mirror;
          }
        }
        reflected = s * L_mirror + (1 - s) * L_air;
      }
      surface = eps * planck.Radiance(temps.At_K(h.material, p_obj)) + (1 - eps) * reflected;
    }
    return tau * surface + (1 - tau) * L_air;
  }

  // What the adaptive rule needs of a footprint corner's ray and hit.
  Corner ShadeCorner(const scenes::Ray& ray, const scenes::RayHit& h) const {
    Corner c;
    c.hit = h.Hit();
    c.instance = h.instance_id;
    c.material = h.material;
    c.actor = h.actor;
    c.part = h.part;
    c.static_index = h.static_index;
    c.primitive = h.primitive;
    c.r = h.distance_m;
    c.n_W = h.normal_W;
    c.ns_W = h.shading_normal_W;
    c.p_W =
        c.hit ? Vec3((ray.origin_W + h.distance_m * ray.direction_W).cast<double>()) : Vec3::Zero();
    Detail detail;
    c.radiance = Radiance(ray, h, 0, &detail);
    c.tau = detail.tau;
    c.mirror = detail.mirror;
    c.mirror_radiance = detail.mirror_radiance;
    return c;
  }

  // What Radiance gives for a ray from the camera centre hitting point p_W of a surface that is
  // not mirror-like (its radiance does not depend on the normal), without tracing it.
  double SurfaceRadiance(const Vec3& p_W, int material, int actor, int part) const {
    const Vec3 o = X_WC.translation();
    const Vec3 v = p_W - o;
    const double r = v.norm();
    const double tau = medium.empty() ? 1.0 : medium.Transmittance(o, v / r, 0.0, r, Band::kLwir);
    const Vec3 p_obj = actor >= 0 ? Vec3(X_PW[actor][part] * p_W) : p_W;
    const double eps = emissivity[material];
    const double surface = eps * planck.Radiance(temps.At_K(material, p_obj)) + (1 - eps) * L_air;
    return tau * surface + (1 - tau) * L_air;
  }
};

void FitF(core::ImageF* image, int w, int h) {
  if (image->width() != w || image->height() != h || image->channels() != 1) {
    *image = core::ImageF(w, h);
  }
}

}  // namespace

ThermalParameters::ThermalParameters() { LoadParameters(DefaultSensorPreset("thermal"), this); }

ThermalParameters ThermalParameters::FromPreset(const SensorPreset& preset) {
  return ParametersFromPreset<ThermalParameters>(preset, "thermal");
}

void ThermalParameters::Validate() const {
  CheckParameters(*this);
  spectral_response.Validate();
}

std::vector<double> GaussianKernel(double sigma_px) {
  if (!(sigma_px > 0)) return {1.0};
  const int r = static_cast<int>(std::ceil(3 * sigma_px));
  std::vector<double> k(2 * r + 1);
  double sum = 0;
  // Each tap is the Gaussian integrated over its pixel, Phi((i + 1/2) / sigma) - Phi((i - 1/2) /
  // sigma): right for blur narrower than a pixel, where point samples would miss most of it.
  const double scale = 1 / (std::sqrt(2.0) * sigma_px);
  for (int i = -r; i <= r; ++i) {
    k[i + r] = 0.5 * (std::erf((i + 0.5) * scale) - std::erf((i - 0.5) * scale));
    sum += k[i + r];
  }
  for (double& x : k) x /= sum;
  return k;
}

void ConvolveValid(const std::vector<double>& in, int in_w, int in_h,
                   const std::vector<double>& kernel, std::vector<double>* out) {
  const int taps = static_cast<int>(kernel.size()), r = taps / 2;
  TOFIR_CHECK(taps % 2 == 1 && in_w > 2 * r && in_h > 2 * r &&
              in.size() == static_cast<std::size_t>(in_w) * in_h);
  const int w = in_w - 2 * r, h = in_h - 2 * r;
  // Horizontal pass over every input row, then vertical.
  std::vector<double> tmp(static_cast<std::size_t>(w) * in_h);
  for (int y = 0; y < in_h; ++y) {
    const double* row = &in[static_cast<std::size_t>(y) * in_w];
    for (int x = 0; x < w; ++x) {
      double s = 0;
      for (int k = 0; k < taps; ++k) s += kernel[k] * row[x + k];
      tmp[static_cast<std::size_t>(y) * w + x] = s;
    }
  }
  out->assign(static_cast<std::size_t>(w) * h, 0.0);
  for (int y = 0; y < h; ++y) {
    for (int k = 0; k < taps; ++k) {
      const double c = kernel[k];
      const double* src = &tmp[static_cast<std::size_t>(y + k) * w];
      double* dst = &(*out)[static_cast<std::size_t>(y) * w];
      for (int x = 0; x < w; ++x) dst[x] += c * src[x];
    }
  }
}

ThermalCamera::ThermalCamera(const ThermalParameters& params, ParticipatingMedium medium)
    : params_(params),
      medium_(std::move(medium)),
      planck_(params.band_um[0], params.band_um[1], params.spectral_response) {
  params_.Validate();
  psf_sigma_px_ = std::hypot(DiffractionSigma_px(), params_.psf_sigma_px);
  psf_kernel_ = GaussianKernel(psf_sigma_px_);
  margin_ = static_cast<int>(psf_kernel_.size()) / 2;
  noise_radiance_ = params_.netd_k * planck_.Derivative(kReference_K);
  range_lo_radiance_ = planck_.Radiance(params_.range_k[0]);
  counts_per_radiance_ = (std::ldexp(1.0, params_.adc_bits) - 1) /
                         (planck_.Radiance(params_.range_k[1]) - range_lo_radiance_);
  const int W = params_.intrinsics.width, H = params_.intrinsics.height, m = margin_;
  vignetting_.resize(static_cast<std::size_t>(W) * H);
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) vignetting_[static_cast<std::size_t>(v) * W + u] = Vignetting(u, v);
  }
  corner_dir_C_ = FootprintCornerDirections(params_.intrinsics, m);
  centre_dir_C_ = PixelCentreDirections(params_.intrinsics, m);
}

double ThermalCamera::DiffractionSigma_px() const {
  const double lambda_um = 0.5 * (params_.band_um[0] + params_.band_um[1]);
  return 0.42 * lambda_um * params_.f_number / params_.pixel_pitch_um;
}

double ThermalCamera::Vignetting(int u, int v) const {
  const core::CameraIntrinsics& K = params_.intrinsics;
  double rho_c2 = 0;
  for (double x : {0.0, K.width - 1.0}) {
    for (double y : {0.0, K.height - 1.0}) {
      rho_c2 = std::max(rho_c2, (x - K.cx) * (x - K.cx) + (y - K.cy) * (y - K.cy));
    }
  }
  const double rho2 = (u - K.cx) * (u - K.cx) + (v - K.cy) * (v - K.cy);
  return rho_c2 > 0 ? 1 - params_.vignetting * rho2 / rho_c2 : 1.0;
}

// The buffers a Render keeps between frames: the footprint corners of the adaptive sampler
// (~7 MB for the A300; every corner is written before it is read) and the fixed pattern of the
// last (seed, sensor) (it never changes from frame to frame).
struct ThermalCamera::Workspace final : SensorWorkspace {
  std::vector<Corner> corners;  // (Wp + 1) x (Hp + 1)
  FixedPattern fpn;
};

std::unique_ptr<SensorState> ThermalCamera::MakeState() const {
  return std::make_unique<ThermalState>();
}

std::unique_ptr<SensorWorkspace> ThermalCamera::MakeWorkspace() const {
  return std::make_unique<Workspace>();
}

void ThermalCamera::Render(const RenderContext& context, const Exposure& exposure,
                           SensorState* state, SensorWorkspace* workspace,
                           SensorFrame* frame) const {
  Render(*context.world, context.scene, *context.poses, context.X_WC, exposure, context.threads,
         &FrameAs<core::ThermalFrame>(frame), StateAs<ThermalState>(state), nullptr, workspace);
}

void ThermalCamera::FixedPatternFor(uint64_t seed, uint64_t sensor_id,
                                    FixedPattern* pattern) const {
  if (pattern->valid && pattern->seed == seed && pattern->sensor_id == sensor_id) return;
  const ThermalParameters& P = params_;
  const int W = P.intrinsics.width, H = P.intrinsics.height;
  const double dLdT = planck_.Derivative(kReference_K);
  const uint64_t noise_stream = static_cast<uint64_t>(core::Stream::kSensorNoise);
  auto key = [&](uint64_t pixel, uint64_t dim) {
    return core::HashKey({seed, noise_stream, kFixedPatternFrame, sensor_id, pixel, 0, dim});
  };
  FixedPattern* fpn = pattern;
  fpn->seed = seed;
  fpn->sensor_id = sensor_id;
  // Row and column offsets: [0, W) columns, [W, W + H) rows.
  fpn->row_col.assign(static_cast<std::size_t>(W) + H, 0.0);
  for (int v = 0; v < H; ++v) {
    fpn->row_col[W + v] = dLdT * P.fpn_row_col_sigma_k * core::NormalAt(key(v, kRow));
  }
  for (int u = 0; u < W; ++u) {
    fpn->row_col[u] = dLdT * P.fpn_row_col_sigma_k * core::NormalAt(key(u, kCol));
  }
  // Each pixel's gain and offset.
  const std::size_t n_pix = static_cast<std::size_t>(W) * H;
  fpn->gain.resize(n_pix);
  fpn->offset.resize(n_pix);
  for (std::size_t p = 0; p < n_pix; ++p) {
    double gain_n = 0, offset_n = 0;
    core::NormalPairAt(key(p, kPixel), &gain_n, &offset_n);
    fpn->gain[p] = P.fpn_gain_sigma * gain_n;
    fpn->offset[p] = dLdT * P.fpn_sigma_k * offset_n;
  }
  fpn->valid = true;
}

void ThermalCamera::Render(const scenes::World& world, scenes::RayScene* scene,
                           const scenes::PoseSource& poses, const CameraPoseFn& X_WC,
                           const Exposure& exposure, int threads, core::ThermalFrame* out,
                           ThermalState* state, ThermalRenderStats* stats,
                           SensorWorkspace* workspace) const {
  std::unique_ptr<SensorWorkspace> local_workspace;
  Workspace& buffers =
      WorkspaceOr<Workspace>(workspace, &local_workspace, [&] { return MakeWorkspace(); });
  const ThermalParameters& P = params_;
  const int W = P.intrinsics.width, H = P.intrinsics.height, m = margin_;
  const int Wp = W + 2 * m, Hp = H + 2 * m, CW = Wp + 1, CH = Hp + 1;
  const int n_pad = Wp * Hp;

  // The scene at the frame time.
  const scenes::WorldPose pose = poses.PoseAt(exposure.time_s);
  scene->SetPose(pose);
  Shader S(P, medium_, planck_, world, *scene, pose, X_WC(pose));
  if (stats != nullptr) S.ray_log = stats->ray_log;

  const int spp = P.samples_per_pixel;
  const int n_strata = static_cast<int>(std::lround(std::sqrt(spp)));
  const StratumJitter jitter({exposure.seed, static_cast<uint64_t>(core::Stream::kPixelSamples),
                              static_cast<uint64_t>(exposure.frame_index), exposure.sensor_id},
                             spp);
  // The mirror radiance for a sample on a flat mirror-like patch (a flat mesh) that at least
  // three of the pixel's corners see: the mean of theirs, when that changes the sample by at most
  // kSpanShare N.
  const double N = noise_radiance_;
  auto mirror_estimate = [&](const scenes::Ray& ray, const scenes::RayHit& h,
                             const Corner* const* corners, double* estimate) {
    if (h.shading_normal_W != h.normal_W) return false;  // a curved mirror: its own mirror ray
    const Vec3 p_W = (ray.origin_W + h.distance_m * ray.direction_W).cast<double>();
    double lo = 0, hi = 0, sum = 0, tau = 0;
    int n = 0;
    for (int q = 0; q < 4; ++q) {
      const Corner& k = *corners[q];
      if (!k.hit || k.mirror < 0 || k.Curved() || k.instance != h.instance_id ||
          k.material != h.material || static_cast<double>(k.n_W.dot(h.normal_W)) < kNormalDot ||
          std::abs(k.n_W.cast<double>().dot(p_W - k.p_W)) > kPlaneTol_m + kPlaneTolRel * k.r) {
        continue;
      }
      lo = n == 0 ? k.mirror_radiance : std::min(lo, k.mirror_radiance);
      hi = n == 0 ? k.mirror_radiance : std::max(hi, k.mirror_radiance);
      tau = std::max(tau, k.tau);
      sum += k.mirror_radiance;
      ++n;
    }
    const double weight = (1 - S.emissivity[h.material]) * S.specularity[h.material];
    if (n < 3 || tau * weight * (hi - lo) > kSpanShare * N) return false;
    *estimate = sum / n;
    return true;
  };
  // Mean radiance over the n x n jittered strata of padded pixel p that fall in the square
  // [x0, x0 + w) x [y0, y0 + w) of the pixel (unit coordinates; the whole pixel by default), in
  // packets of 16 rays; with the square's `corners` (adaptive sampling) samples take
  // mirror_estimate where it holds.
  auto footprint = [&](int p, const Corner* const* corners, double x0 = 0, double y0 = 0,
                       double w = 1) {
    const int i = p % Wp, j = p / Wp;
    scenes::Ray rays[kPacket];
    scenes::RayHit hits[kPacket];
    double sum = 0;
    int count = 0, traced = 0, samples = 0;
    // All corners on one triangle of a curved mirror: a stratum that lands on that triangle takes
    // its hit from the triangle without a BVH query (the reference's hit up to rounding; the
    // no-feature assumption of every corner rule), then traces its mirror ray as usual.
    scenes::RayHit triangle;
    bool on_triangle = corners != nullptr;
    for (int q = 0; on_triangle && q < 4; ++q) {
      const Corner& k = *corners[q];
      on_triangle = k.hit && k.Curved() && S.IsMirror(k.material) &&
                    k.static_index == corners[0]->static_index && k.actor == corners[0]->actor &&
                    k.part == corners[0]->part && k.primitive == corners[0]->primitive;
    }
    if (on_triangle) {
      triangle.distance_m = static_cast<float>(corners[0]->r);
      triangle.static_index = corners[0]->static_index;
      triangle.actor = corners[0]->actor;
      triangle.part = corners[0]->part;
      triangle.primitive = corners[0]->primitive;
    }
    auto trace = [&] {
      scene->Intersect16(rays, count, hits);
      S.Log(rays, count);
      for (int k = 0; k < count; ++k) {
        double estimate = 0;
        const bool shared = corners != nullptr && hits[k].Hit() && S.IsMirror(hits[k].material) &&
                            mirror_estimate(rays[k], hits[k], corners, &estimate);
        sum += S.Radiance(rays[k], hits[k], 0, nullptr, shared ? &estimate : nullptr);
      }
      traced += count;
      samples += count;
      count = 0;
    };
    for (int s = 0; s < spp; ++s) {
      Vec3 dir = centre_dir_C_[p];
      if (spp > 1) {
        const int sx = s % n_strata, sy = s / n_strata;
        double ux = 0, uy = 0;
        jitter.At(p, s, &ux, &uy);
        const double x = (sx + ux) / n_strata, y = (sy + uy) / n_strata;
        if (x < x0 || x >= x0 + w || y < y0 || y >= y0 + w) continue;
        dir = P.intrinsics.RayDirection(core::Vec2(i - m - 0.5 + x, j - m - 0.5 + y));
      }
      rays[count] = S.MakeRay(dir);
      scenes::RayHit direct;
      if (on_triangle && scene->IntersectSameTriangle(triangle, rays[count], &direct)) {
        sum += S.Radiance(rays[count], direct, 0);
        ++samples;
        continue;
      }
      if (++count == kPacket) trace();
    }
    if (count > 0) trace();
    S.primary += traced;
    return sum / samples;
  };

  // The strata of pixel p that fall in the square [x0, x0 + w) x [y0, y0 + w) of the pixel (unit
  // coordinates) on one planar surface patch spanned by that square's corners (c[0] at (x0, y0),
  // c[1] (x0 + w, y0), c[2] (x0, y0 + w), c[3] (x0 + w, y0 + w)): each sample's point is the
  // bilinear blend of the corner points, shaded without a ray (SurfaceRadiance); their mean.
  auto texture_patch = [&](int p, const Corner* const* c, double x0, double y0, double w) {
    double sum = 0;
    int n = 0;
    for (int s = 0; s < spp; ++s) {
      const int sx = s % n_strata, sy = s / n_strata;
      double ux = 0, uy = 0;
      jitter.At(p, s, &ux, &uy);
      const double x = ((sx + ux) / n_strata - x0) / w;
      const double y = ((sy + uy) / n_strata - y0) / w;
      if (x < 0 || x >= 1 || y < 0 || y >= 1) continue;
      const Vec3 p_W = (1 - y) * ((1 - x) * c[0]->p_W + x * c[1]->p_W) +
                       y * ((1 - x) * c[2]->p_W + x * c[3]->p_W);
      sum += S.SurfaceRadiance(p_W, c[0]->material, c[0]->actor, c[0]->part);
      ++n;
    }
    // (Every quarter of a pixel holds at least one of n x n >= 2 x 2 strata.)
    return sum / n;
  };

  // Scene radiance per padded pixel (W m^-2 sr^-1, mean over the footprint).
  std::vector<double> radiance(n_pad);
  const bool adaptive = P.sampling == ThermalSampling::kAdaptive && spp > 1;
  if (!adaptive) {
    core::ParallelFor(n_pad, 64, threads, [&](int64_t b, int64_t e) {
      for (int64_t p = b; p < e; ++p) radiance[p] = footprint(static_cast<int>(p), nullptr);
    });
  } else {
    // Footprint corners in 4 x 4 packets, in the workspace's buffer (kept between frames: a fresh
    // allocation costs page faults every frame).
    std::vector<Corner>& corners = buffers.corners;
    corners.resize(static_cast<std::size_t>(CW) * CH);
    const int tiles_x = (CW + 3) / 4, tiles_y = (CH + 3) / 4;
    core::ParallelFor(
        static_cast<int64_t>(tiles_x) * tiles_y, 8, threads, [&](int64_t b, int64_t e) {
          scenes::Ray rays[kPacket];
          scenes::RayHit hits[kPacket];
          int index[kPacket];
          for (int64_t t = b; t < e; ++t) {
            const int tx = static_cast<int>(t % tiles_x), ty = static_cast<int>(t / tiles_x);
            int count = 0;
            for (int j = ty * 4; j < std::min(CH, ty * 4 + 4); ++j) {
              for (int i = tx * 4; i < std::min(CW, tx * 4 + 4); ++i) {
                index[count] = j * CW + i;
                rays[count++] = S.MakeRay(corner_dir_C_[j * CW + i]);
              }
            }
            scene->Intersect16(rays, count, hits);
            S.Log(rays, count);
            for (int k = 0; k < count; ++k) corners[index[k]] = S.ShadeCorner(rays[k], hits[k]);
            S.primary += count;
          }
        });
    // Smooth pixels take the mean of their corners; the others are supersampled (the rule and
    // its bounds: the comment at the top of this file).
    // kSmooth: the corner mean; kTexture: one planar patch of a non-mirror surface whose texture
    // is not resolved by the corners (texture_patch); kRefine: one non-mirror surface that is
    // neither (refine); kEdge: rays (footprint).
    enum Kind { kSmooth, kTexture, kRefine, kEdge };
    const NoiseBounds worst_noise = WorstTemperatureNoiseBounds();
    auto classify = [&](const Corner* c[4]) {
      const Corner& a = *c[0];
      double lo = a.radiance, hi = a.radiance, h = 0, off_plane = 0, amplitude = 0;
      bool one_surface = true, same_part = true, same_mirror = true, any_mirror = false;
      for (int i = 0; i < 4; ++i) {
        const Corner& b = *c[i];
        lo = std::min(lo, b.radiance);
        hi = std::max(hi, b.radiance);
        one_surface = one_surface && b.hit == a.hit &&
                      (!a.hit || (b.instance == a.instance && b.material == a.material));
        same_mirror = same_mirror && b.mirror == a.mirror;
        if (!b.hit) continue;
        any_mirror = any_mirror || S.IsMirror(b.material);
        amplitude = std::max(amplitude, b.tau * S.texture_amplitude[b.material]);
        for (int j = i + 1; j < 4; ++j) {
          const Corner& d = *c[j];
          if (!d.hit) continue;
          const Vec3 bd = d.p_W - b.p_W;
          h = std::max(h, bd.norm());
          off_plane = std::max({off_plane, std::abs(b.n_W.cast<double>().dot(bd)),
                                std::abs(d.n_W.cast<double>().dot(bd))});
        }
        same_part = same_part && b.actor == a.actor && b.part == a.part;
      }
      if (any_mirror) {
        // The reflected ray depends on the normal: one flat patch of one mirror-like surface on a
        // flat mesh (a curved mirror minifies its image: rays).
        if (!one_surface || a.Curved()) return kEdge;
        for (int i = 1; i < 4; ++i) {
          const Corner& b = *c[i];
          if (b.Curved() || static_cast<double>(a.n_W.dot(b.n_W)) < kNormalDot) return kEdge;
          if (std::abs(a.n_W.cast<double>().dot(b.p_W - a.p_W)) > kPlaneTol_m + kPlaneTolRel * a.r)
            return kEdge;
        }
      }
      // The noise bounds: the worst case of any cell, or, where that fails the span rule on one
      // part of one surface, those of the cells the corners' box touches, padded by off_plane
      // (the surface between the corners leaves their chords by <= off_plane / 2) and by the
      // rounding of the hit points (float rays).
      NoiseBounds noise = worst_noise;
      double texture = amplitude * TextureBound(h, noise);
      if (hi - lo + texture > kSpanShare * N && one_surface && same_part && a.hit &&
          amplitude > 0) {
        Vec3 box_lo = Vec3::Constant(std::numeric_limits<double>::infinity()), box_hi = -box_lo;
        for (int i = 0; i < 4; ++i) {
          const Vec3 p = a.actor >= 0 ? Vec3(S.X_PW[a.actor][a.part] * c[i]->p_W) : c[i]->p_W;
          box_lo = box_lo.cwiseMin(p);
          box_hi = box_hi.cwiseMax(p);
        }
        const Vec3 pad = Vec3::Constant(off_plane + kBoxRounding_m);
        noise = S.temps.NoiseBoundsIn(a.material, box_lo - pad, box_hi + pad);
        texture = amplitude * TextureBound(h, noise);
      }
      if (hi - lo + texture <= kSpanShare * N) return kSmooth;
      if (!one_surface || !same_mirror) return kEdge;
      const double patch_error = amplitude * noise.gradient_per_m * 0.5 * off_plane;
      if (!any_mirror && texture + patch_error <= kTextureNetdShare * N) return kSmooth;
      const double kh = kFinestWavenumber_per_m * h;
      if (kh <= 1 && (hi - lo) * kh / 12 <= kSmoothError * N) return kSmooth;
      // The bilinear patch stays within off_plane / 2 of the surface, which moves the texture by
      // at most amplitude * |grad n| * off_plane / 2.
      if (!a.hit || any_mirror || !same_part) return kEdge;
      if (patch_error <= kTextureNetdShare * N) return kTexture;
      // Quarters: the texture bound falls as h^2 and the patch's offset at least as h, so most
      // quarters of one surface pass where the pixel fails (5 + 4 k rays for k that do not).
      if (patch_error > kHopelessQuarters * kTextureNetdShare * N &&
          amplitude * TextureBound(0.5 * h, noise) > kTextureNetdShare * N) {
        return kEdge;
      }
      return kRefine;
    };
    // A kRefine pixel split into four squares by five more rays (its centre and edge midpoints),
    // each square classified as a pixel, one that needs rays tracing the strata that fall in it:
    // the mean of the four (each within the bounds of the rule or the reference's own rays, so
    // their mean too).
    auto refine = [&](int p, const Corner* c[4]) {
      const int i = p % Wp, j = p / Wp;
      // top, left, centre, right, bottom, in pixel units from the corner c[0]
      const double at[5][2] = {{0.5, 0}, {0, 0.5}, {0.5, 0.5}, {1, 0.5}, {0.5, 1}};
      scenes::Ray rays[5];
      scenes::RayHit hits[5];
      for (int k = 0; k < 5; ++k) {
        rays[k] = S.MakeRay(
            P.intrinsics.RayDirection(core::Vec2(i - m - 0.5 + at[k][0], j - m - 0.5 + at[k][1])));
      }
      scene->Intersect16(rays, 5, hits);
      S.Log(rays, 5);
      S.primary += 5;
      Corner mid[5];
      for (int k = 0; k < 5; ++k) mid[k] = S.ShadeCorner(rays[k], hits[k]);
      const Corner* squares[4][4] = {{c[0], &mid[0], &mid[1], &mid[2]},
                                     {&mid[0], c[1], &mid[2], &mid[3]},
                                     {&mid[1], &mid[2], c[2], &mid[4]},
                                     {&mid[2], &mid[3], &mid[4], c[3]}};
      double sum = 0;
      for (int q = 0; q < 4; ++q) {
        const Corner** sq = squares[q];
        const Kind kind = classify(sq);
        if (kind == kSmooth) {
          sum += 0.25 * (sq[0]->radiance + sq[1]->radiance + sq[2]->radiance + sq[3]->radiance);
        } else if (kind == kTexture) {
          sum += texture_patch(p, sq, 0.5 * (q % 2), 0.5 * (q / 2), 0.5);
        } else {
          sum += footprint(p, sq, 0.5 * (q % 2), 0.5 * (q / 2), 0.5);
        }
      }
      return 0.25 * sum;
    };
    core::ParallelFor(n_pad, 64, threads, [&](int64_t b, int64_t e) {
      for (int64_t p = b; p < e; ++p) {
        const int i = static_cast<int>(p % Wp), j = static_cast<int>(p / Wp);
        const Corner* c[4] = {&corners[j * CW + i], &corners[j * CW + i + 1],
                              &corners[(j + 1) * CW + i], &corners[(j + 1) * CW + i + 1]};
        const Kind kind = classify(c);
        if (kind == kSmooth) {
          radiance[p] = 0.25 * (c[0]->radiance + c[1]->radiance + c[2]->radiance + c[3]->radiance);
        } else if (kind == kTexture) {
          radiance[p] = texture_patch(static_cast<int>(p), c, 0, 0, 1);
          ++S.textured;
        } else if (kind == kRefine) {
          radiance[p] = refine(static_cast<int>(p), c);
          ++S.refined;
        } else {
          radiance[p] = footprint(static_cast<int>(p), c);
          ++S.edges;
        }
      }
    });
  }

  // Optics: the Gaussian PSF over the padded image gives the W x H optical image.
  std::vector<double> optical;
  ConvolveValid(radiance, Wp, Hp, psf_kernel_, &optical);

  // Bolometer lag (first order, time constant tau): between frames the detector relaxes towards
  // the scene, S_n = L_n + (S_{n-1} - L_n) exp(-dt / tau), the scene held at L_n over the frame
  // interval dt (zero-order hold). Without a valid state the detector starts settled.
  const std::size_t n_pix = static_cast<std::size_t>(W) * H;
  const bool have_history = state != nullptr && state->valid && state->signal.size() == n_pix &&
                            exposure.time_s > state->time_s;
  const double dt = have_history ? exposure.time_s - state->time_s : 0.0;
  if (have_history && P.time_constant_s > 0) {
    const double a = std::exp(-dt / P.time_constant_s);
    for (std::size_t p = 0; p < n_pix; ++p) {
      optical[p] += (state->signal[p] - optical[p]) * a;
    }
  }
  if (state != nullptr) {
    state->signal = optical;
    state->time_s = exposure.time_s;
    state->valid = true;
  }

  // Detector: vignetting, residual fixed pattern, temporal noise, ADC.
  out->frame_index = exposure.frame_index;
  out->time_s = exposure.time_s;
  out->mode = P.output_mode;
  out->adc_bits = P.adc_bits;
  out->range_min_K = P.range_k[0];
  out->range_max_K = P.range_k[1];
  if (out->counts.width() != W || out->counts.height() != H) out->counts = core::ImageU16(W, H);
  const double counts_max = std::ldexp(1.0, P.adc_bits) - 1;
  const double G = counts_per_radiance_, L0 = range_lo_radiance_;
  const double dLdT = planck_.Derivative(kReference_K);
  const double L_nuc = planck_.Radiance(kReference_K);
  const bool relative = P.output_mode == core::ThermalMode::kRelative;
  double drift = 0;
  if (relative && P.noise) {
    // Slow offset drift of an uncorrected (shutterless) camera: a sinusoid of random phase.
    const double phase =
        2 * core::kPi *
        core::UniformAt({exposure.seed, static_cast<uint64_t>(core::Stream::kSensorNoise),
                         kFixedPatternFrame, exposure.sensor_id, 0x64726674ull});
    drift = P.drift_k * dLdT * std::sin(2 * core::kPi * exposure.time_s / P.drift_period_s + phase);
  }
  const uint64_t noise_stream = static_cast<uint64_t>(core::Stream::kSensorNoise);
  auto noise_key = [&](uint64_t frame, uint64_t pixel, uint64_t dim) {
    return core::HashKey({exposure.seed, noise_stream, frame, exposure.sensor_id, pixel, 0, dim});
  };
  // The residual fixed pattern of this (seed, sensor), in radiance units (kept in the workspace:
  // it never changes from frame to frame).
  const FixedPattern* fpn = &buffers.fpn;
  if (P.noise) FixedPatternFor(exposure.seed, exposure.sensor_id, &buffers.fpn);
  std::vector<double> raw(n_pix);
  core::ParallelFor(static_cast<int64_t>(n_pix), 256, threads, [&](int64_t b, int64_t e) {
    for (int64_t p = b; p < e; ++p) {
      const int u = static_cast<int>(p % W), v = static_cast<int>(p / W);
      double x = vignetting_[p] * optical[p];
      if (P.noise) {
        x += fpn->gain[p] * (x - L_nuc);
        x += fpn->offset[p] + fpn->row_col[u] + fpn->row_col[W + v];
        x += noise_radiance_ *
             core::NormalAt(noise_key(static_cast<uint64_t>(exposure.frame_index), p, kTemporal));
        x += drift;
      }
      raw[p] = std::clamp(std::round((x - L0) * G), 0.0, counts_max);
    }
  });

  if (!relative) {
    // Radiometric calibration: counts -> detector radiance -> flat field (1 / V) -> the
    // blackbody temperature of that radiance.
    FitF(&out->temperature_K, W, H);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    core::ParallelFor(static_cast<int64_t>(n_pix), 256, threads, [&](int64_t b, int64_t e) {
      for (int64_t p = b; p < e; ++p) {
        out->counts.data()[p] = static_cast<uint16_t>(raw[p]);
        if (raw[p] <= 0 || raw[p] >= counts_max) {
          out->temperature_K.data()[p] = nan;
          continue;
        }
        const double L = (raw[p] / G + L0) / vignetting_[p];
        out->temperature_K.data()[p] = static_cast<float>(planck_.Temperature_K(L));
      }
    });
  } else {
    // Automatic gain/offset: the 1 % and 99 % points of the raw counts (smoothed over frames
    // with agc_time_constant_s when a state is given) map linearly onto 10 % and 90 % of the
    // output range. The map is increasing, so the order of temperatures is kept.
    out->temperature_K = core::ImageF();
    std::vector<double> sorted = raw;
    const std::size_t i_lo = static_cast<std::size_t>(kAgcLowQuantile * (n_pix - 1));
    const std::size_t i_hi = static_cast<std::size_t>(kAgcHighQuantile * (n_pix - 1));
    std::nth_element(sorted.begin(), sorted.begin() + i_lo, sorted.end());
    double lo = sorted[i_lo];
    std::nth_element(sorted.begin(), sorted.begin() + i_hi, sorted.end());
    double hi = sorted[i_hi];
    if (state != nullptr) {
      if (have_history && P.agc_time_constant_s > 0) {
        const double a = 1 - std::exp(-dt / P.agc_time_constant_s);
        lo = state->agc_lo + a * (lo - state->agc_lo);
        hi = state->agc_hi + a * (hi - state->agc_hi);
      }
      state->agc_lo = lo;
      state->agc_hi = hi;
    }
    const double span = std::max(hi - lo, kAgcMinSpan_K * dLdT * G);
    for (std::size_t p = 0; p < n_pix; ++p) {
      const double y =
          counts_max * (kAgcOutLow + (kAgcOutHigh - kAgcOutLow) * (raw[p] - lo) / span);
      out->counts.data()[p] = static_cast<uint16_t>(std::clamp(std::round(y), 0.0, counts_max));
    }
  }

  if (stats != nullptr) {
    stats->primary_rays = S.primary;
    stats->reflection_rays = S.mirror_rays;
    stats->rays = stats->primary_rays + stats->reflection_rays;
    stats->edge_pixels = S.edges;
    stats->texture_pixels = S.textured;
    stats->refined_pixels = S.refined;
    stats->pixels = n_pad;
  }
}

core::ImageU16 ThermalCentiKelvin(const core::ThermalFrame& frame) {
  core::ImageU16 ck(frame.width(), frame.height());
  if (frame.mode != core::ThermalMode::kRadiometric || frame.temperature_K.empty()) return ck;
  for (std::size_t i = 0; i < ck.size(); ++i) {
    const double t = frame.temperature_K.data()[i];
    ck.data()[i] =
        std::isfinite(t) ? static_cast<uint16_t>(std::clamp(std::round(100 * t), 1.0, 65535.0)) : 0;
  }
  return ck;
}

core::ImageU8 ThermalPreview(const core::ThermalFrame& frame, double min_K, double max_K) {
  const int W = frame.width(), H = frame.height();
  TOFIR_CHECK(max_K > min_K);
  const bool radiometric =
      frame.mode == core::ThermalMode::kRadiometric && !frame.temperature_K.empty();
  cv::Mat grey(H, W, CV_8UC1), valid(H, W, CV_8UC1);
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      double s = 0;
      bool ok = true;
      if (radiometric) {
        const double t = frame.temperature_K.at(x, y);
        ok = std::isfinite(t);
        s = ok ? (t - min_K) / (max_K - min_K) : 0;
      } else {
        s = frame.counts.at(x, y) / static_cast<double>(frame.counts_max());
      }
      grey.at<uint8_t>(y, x) = static_cast<uint8_t>(std::lround(255 * std::clamp(s, 0.0, 1.0)));
      valid.at<uint8_t>(y, x) = ok ? 1 : 0;
    }
  }
  cv::Mat bgr;
  cv::applyColorMap(grey, bgr, cv::COLORMAP_INFERNO);
  core::ImageU8 rgb(W, H, 3);
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      if (!valid.at<uint8_t>(y, x)) continue;
      const cv::Vec3b c = bgr.at<cv::Vec3b>(y, x);
      for (int k = 0; k < 3; ++k) rgb.at(x, y, k) = c[2 - k];
    }
  }
  return rgb;
}

ThermalPngImages ThermalFrameToPngImages(const core::ThermalFrame& frame, double preview_min_K,
                                         double preview_max_K) {
  ThermalPngImages png;
  png.centi_kelvin = ThermalCentiKelvin(frame);
  png.counts = frame.counts;
  png.preview = ThermalPreview(frame, preview_min_K, preview_max_K);
  return png;
}

}  // namespace tofir::sensors
