#include "sensor_models/tof_camera.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <mutex>
#include <string>

#include "core/error.h"
#include "core/rng.h"
#include "core/threading.h"

namespace tofir::sensors {
namespace {

using cd = std::complex<double>;
using core::Transform;
using core::Vec3;

constexpr double kPlanck_Js = 6.62607015e-34;
// Rays per batch (corner tiles, footprints, lamp shadows).
constexpr int kPacket = 16;

// Adaptive sampling (docs/tof.md "Adaptive sampling rule"): a pixel takes the mean of its four
// footprint corners when a bound on that mean's error against the footprint integral, relative to
// the pixel's phasor, is at most kNoiseFraction of the pixel's own phase noise sigma_phi =
// sqrt(B + s_r^2) / (sqrt2 A) (from the corners' electrons; sigma_A / A is the same number).
// On one continuous surface (same instance, material and part) the bound is
//   rho_w k dr + k dr^2 / (6 r) + (k dr)^3 / 24 + (k dr)^2 / 8 + k m / 2:
// the weight centroid shift (rho_w = (w_max - w_min) / (w_max + w_min) of the corners' surface
// amplitudes), the range curvature of a plane, the higher phase orders, the amplitude loss, and
// m, the largest tangent-plane mismatch between neighbouring corners (steps and kinks). Across
// instances or materials it is the diameter of the corner phasors (the corner mean and the
// footprint mean both lie in their hull). The series holds for k dr <= kMaxCornerPhaseSpread_rad.
constexpr double kNoiseFraction = 0.1;
constexpr double kMaxCornerPhaseSpread_rad = 1.0;
// Bucket reuse: buckets 1-3 predict a corner's return from bucket 0's corner mesh moved rigidly
// with its part, except within (relative flow + kReuseMargin_px) of a pixel that is not one
// continuous surface (occlusion can change only there: the occluding side moves against the
// other by their relative flow) and within kBorderBand_px of the image border (what enters from
// outside is unknown to bucket 0). The margin is for occluding contours of curved surfaces, whose
// rim slides over the surface and so moves by more than the flow of the points the corners hit.
constexpr double kReuseMargin_px = 0.25;
constexpr int kBorderBand_px = 2;
// Ray time of the corner rays within their bucket.
constexpr float kCornerTime = 0.5f;
// Confidence = SNR^2 / (SNR^2 + kSnrHalf^2): 0.5 at a phase SNR of 10 (sigma_phi = 0.1 rad).
constexpr double kSnrHalf = 10.0;
// Relative accuracy of the local-medium backscatter quadrature (of its dc part).
constexpr double kBackscatterTol = 1e-5;
// Footprints of at most this many rays keep their directions and LED intensities for the frame's
// later buckets (n_pix x this x 32 bytes per rendering thread: 13 MB for the SR4000).
constexpr int kCachedFootprintRays = 16;
// Lamps adding less irradiance than this (0.2 % of the default uniform ambient) get no shadow ray.
constexpr double kLampCutoff_w_m2 = 1e-5;

// The light of one ray or of one pixel, in radiance units (W m^-2 sr^-1) before the conversion
// to electrons: `n` all modulated light (surface + backscatter), `z` its phasor, `amb` the
// unmodulated ambient light.
struct Light {
  double n = 0;
  cd z = 0;
  double amb = 0;
  Light& operator+=(const Light& o) {
    n += o.n;
    z += o.z;
    amb += o.amb;
    return *this;
  }
  Light operator*(double s) const { return {n * s, z * s, amb * s}; }
};

// A footprint corner's return: what the adaptive rule compares, its light, and where it hit in
// the frame of the rigid part it hit (statics: the world), for predicting later buckets.
struct Corner {
  bool hit = false;
  uint16_t instance = 0;
  int material = -1;
  int part = -1;  // -1: static geometry; else the global actor part index (FrameRenderer::parts)
  Vec3 p_W = Vec3::Zero();
  Vec3 d_W = Vec3::UnitZ();  // the corner ray's direction
  core::Vec3f n_W = core::Vec3f::Zero();
  Vec3 p_S = Vec3::Zero(), n_S = Vec3::Zero();  // hit point and normal in the part's frame
  double r = 0;
  cd surface = 0;          // the surface's share of light.z
  double surface_abs = 0;  // |surface|
  Light light;
};

// The camera over one bucket's integration: X_b at ray time 0, X_e at 1, rotation by slerp and
// translation linearly between them (as Embree moves the actors). The quaternions, and the pose at
// kCornerTime with its inverse, are taken once per bucket rather than per ray.
class BucketMotion {
 public:
  BucketMotion() = default;
  BucketMotion(const Transform& X_b, const Transform& X_e)
      : X_b_(X_b),
        X_e_(X_e),
        still_(X_b.isApprox(X_e, 0)),
        q_b_(X_b.linear()),
        q_e_(X_e.linear()),
        X_corner_(At(kCornerTime)),
        X_corner_inv_(X_corner_.inverse()) {}

  const Transform& begin() const { return X_b_; }
  const Transform& AtCornerTime() const { return X_corner_; }
  const Transform& InverseAtCornerTime() const { return X_corner_inv_; }
  Transform At(double t) const {
    if (t <= 0 || still_) return X_b_;
    if (t >= 1) return X_e_;
    Transform X = Transform::Identity();
    X.linear() = q_b_.slerp(t, q_e_).toRotationMatrix();
    X.translation() = (1 - t) * X_b_.translation() + t * X_e_.translation();
    return X;
  }

 private:
  Transform X_b_ = Transform::Identity(), X_e_ = Transform::Identity();
  bool still_ = true;
  Eigen::Quaterniond q_b_ = Eigen::Quaterniond::Identity(), q_e_ = Eigen::Quaterniond::Identity();
  Transform X_corner_ = Transform::Identity(), X_corner_inv_ = Transform::Identity().inverse();
};

bool SameTransform(const Transform& a, const Transform& b) {
  return (a.matrix() - b.matrix()).cwiseAbs().maxCoeff() < 1e-12;
}

// Poisson sample of mean `mean` from a key: Knuth's product method below 50, the normal
// approximation (rounded) above, where its error in variance is < 1 %.
double PoissonAt(double mean, uint64_t key) {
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
  return std::max(0.0, std::round(mean + std::sqrt(mean) * core::NormalAt(key)));
}

// A unit vector in the hemisphere around n, cosine-distributed, from two uniforms.
Vec3 CosineHemisphere(const Vec3& n, double u1, double u2) {
  const Vec3 a = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 t = n.cross(a).normalized(), b = n.cross(t);
  const double r = std::sqrt(u1), phi = 2 * core::kPi * u2;
  return (r * std::cos(phi) * t + r * std::sin(phi) * b + std::sqrt(std::max(0.0, 1 - u1)) * n)
      .normalized();
}

void Fit(core::ImageF* image, int w, int h, int c = 1) {
  if (image->width() != w || image->height() != h || image->channels() != c) {
    *image = core::ImageF(w, h, c);
  }
}

}  // namespace

ToFParameters ToFParameters::FromPreset(const SensorPreset& preset) {
  if (preset.type != "tof") {
    throw core::Error("sensor model '" + preset.model + "' is " + preset.type + ", not tof");
  }
  ToFParameters p;
  p.intrinsics = preset.intrinsics;
  p.max_range_m = preset.max_range_m;
  p.modulation_mhz = preset.Number("modulation_mhz");
  p.integration_time_s = preset.Number("integration_time_s");
  p.readout_time_s = preset.Number("readout_time_s");
  p.focal_length_mm = preset.Number("focal_length_mm");
  p.pixel_pitch_um = preset.Number("pixel_pitch_um");
  p.f_number = preset.Number("f_number");
  p.quantum_efficiency = preset.Number("quantum_efficiency");
  p.demodulation_contrast = preset.Number("demodulation_contrast");
  p.led_wavelength_nm = preset.Number("led_wavelength_nm");
  p.led_power_w = preset.Number("led_power_w");
  p.led_half_angle_deg = preset.Number("led_half_angle_deg");
  p.led_overlap_distance_m = preset.Number("led_overlap_distance_m");
  p.ambient_irradiance_w_m2 = preset.Number("ambient_irradiance_w_m2");
  p.full_well_e = preset.Number("full_well_e");
  p.read_noise_e = preset.Number("read_noise_e");
  p.adc_bits = static_cast<int>(preset.Number("adc_bits"));
  p.min_snr = preset.Number("min_snr");
  p.samples_per_pixel = static_cast<int>(preset.Number("samples_per_pixel"));
  p.sampling =
      preset.Text("sampling") == "brute_force" ? ToFSampling::kBruteForce : ToFSampling::kAdaptive;
  p.multipath = preset.Text("multipath") == "one_bounce";
  p.multipath_samples = static_cast<int>(preset.Number("multipath_samples"));
  try {
    p.Validate();
  } catch (const core::Error& e) {
    throw core::Error("sensor model '" + preset.model + "': " + e.message());
  }
  return p;
}

void ToFParameters::Validate() const {
  auto require = [](bool ok, const char* key, const std::string& what) {
    if (!ok) throw core::Error(std::string(key) + " must be " + what);
  };
  require(intrinsics.width > 0 && intrinsics.height > 0, "width_px/height_px", "> 0");
  require(max_range_m > 0, "max_range_m", "> 0");
  require(modulation_mhz > 0, "modulation_mhz", "> 0");
  require(integration_time_s > 0, "integration_time_s", "> 0");
  require(readout_time_s >= 0, "readout_time_s", ">= 0");
  require(focal_length_mm > 0 && pixel_pitch_um > 0 && f_number > 0,
          "focal_length_mm/pixel_pitch_um/f_number", "> 0");
  require(quantum_efficiency > 0 && quantum_efficiency <= 1, "quantum_efficiency", "in (0, 1]");
  require(demodulation_contrast > 0 && demodulation_contrast <= 1, "demodulation_contrast",
          "in (0, 1]");
  require(led_power_w > 0 && led_wavelength_nm > 0, "led_power_w/led_wavelength_nm", "> 0");
  require(led_half_angle_deg > 0 && led_half_angle_deg < 90, "led_half_angle_deg", "in (0, 90)");
  require(led_overlap_distance_m > 0, "led_overlap_distance_m", "> 0");
  require(ambient_irradiance_w_m2 >= 0, "ambient_irradiance_w_m2", ">= 0");
  require(full_well_e > 0 && read_noise_e >= 0, "full_well_e/read_noise_e", "positive");
  require(adc_bits >= 1 && adc_bits <= 32, "adc_bits", "in [1, 32]");
  require(min_snr >= 0, "min_snr", ">= 0");
  const int n = static_cast<int>(std::lround(std::sqrt(samples_per_pixel)));
  require(samples_per_pixel >= 1 && samples_per_pixel <= 256 && n * n == samples_per_pixel,
          "samples_per_pixel", "a square number in [1, 256] (n x n strata)");
  require(multipath_samples >= 1 && multipath_samples <= 1024, "multipath_samples", "in [1, 1024]");
}

ToFCamera::ToFCamera(const ToFParameters& params, ParticipatingMedium medium)
    : params_(params), medium_(std::move(medium)) {
  params_.Validate();
  // I = I0 cos^m(theta) with I(theta_half) = I0 / 2.
  led_exponent_ = std::log(0.5) / std::log(std::cos(core::DegToRad(params_.led_half_angle_deg)));
  backscatter_table_ = HomogeneousBackscatterTable(medium_, params_.max_range_m, Wavenumber_per_m(),
                                                   params_.led_overlap_distance_m);
  const int W = params_.intrinsics.width, H = params_.intrinsics.height;
  corner_dir_C_.resize(static_cast<std::size_t>(W + 1) * (H + 1));
  for (int j = 0; j <= H; ++j) {
    for (int i = 0; i <= W; ++i) {
      corner_dir_C_[static_cast<std::size_t>(j) * (W + 1) + i] =
          params_.intrinsics.RayDirection(core::Vec2(i - 0.5, j - 0.5));
    }
  }
  centre_dir_C_.resize(static_cast<std::size_t>(W) * H);
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      centre_dir_C_[static_cast<std::size_t>(v) * W + u] =
          params_.intrinsics.RayDirection(core::Vec2(u, v));
    }
  }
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
}

double ToFBucketOffset_s(const ToFParameters& params, int k) {
  return k * (params.integration_time_s + params.readout_time_s);
}

double ToFCamera::BucketOffset_s(int k) const { return ToFBucketOffset_s(params_, k); }

double ToFCamera::UnambiguousRange_m() const {
  return core::kSpeedOfLight_mps / (2e6 * params_.modulation_mhz);
}

double ToFCamera::Wavenumber_per_m() const {
  return 4 * core::kPi * params_.modulation_mhz * 1e6 / core::kSpeedOfLight_mps;
}

double ToFCamera::LedIntensity_w_sr(double cos_theta) const {
  if (!(cos_theta > 0)) return 0;
  const double i0 = params_.led_power_w * (led_exponent_ + 1) / (2 * core::kPi);
  return i0 * std::pow(cos_theta, led_exponent_);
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

// One frame's rendering state: the camera, the posed scene and the accumulated light per pixel
// and bucket.
namespace {

struct FrameRenderer {
  FrameRenderer(const ToFCamera& cam_, const ParticipatingMedium& medium_,
                const scenes::World& world_, const scenes::RayScene& scene_,
                const std::vector<core::Vec3>& corner_dir_C_,
                const std::vector<core::Vec3>& centre_dir_C_,
                const std::vector<double>& corner_led_w_sr_, const std::vector<double>& electrons_,
                const ToFExposure& exposure_, int threads_)
      : cam(cam_),
        P(cam_.params()),
        medium(medium_),
        world(world_),
        scene(scene_),
        corner_dir_C(corner_dir_C_),
        centre_dir_C(centre_dir_C_),
        corner_led_w_sr(corner_led_w_sr_),
        electrons(electrons_),
        exposure(exposure_),
        threads(threads_),
        W(cam_.params().intrinsics.width),
        H(cam_.params().intrinsics.height),
        k_w(cam_.Wavenumber_per_m()) {
    for (const scenes::Material& m : world.materials.all()) {
      reflectance.push_back(m.reflectance_nir);
    }
    int parts_before = 0;
    for (const scenes::Actor& a : world.actors) {
      part_offset.push_back(parts_before);
      parts_before += static_cast<int>(a.parts.size());
    }
    const uint64_t frame = static_cast<uint64_t>(exposure.frame_index);
    samples_key = core::KeyHash({exposure.seed, static_cast<uint64_t>(core::Stream::kPixelSamples),
                                 frame, exposure.sensor_id});
    noise_key = core::KeyHash({exposure.seed, static_cast<uint64_t>(core::Stream::kSensorNoise),
                               frame, exposure.sensor_id});
  }

  const ToFCamera& cam;
  const ToFParameters& P;
  const ParticipatingMedium& medium;
  const scenes::World& world;
  const scenes::RayScene& scene;
  const std::vector<core::Vec3>& corner_dir_C;
  const std::vector<core::Vec3>& centre_dir_C;
  const std::vector<double>& corner_led_w_sr;  // [corner]: LED intensity towards it
  const std::vector<double>& electrons;        // [pixel]: electrons per bucket per unit radiance
  ToFExposure exposure;
  int threads = 1;
  int W = 0, H = 0;
  double k_w = 0;                        // 4 pi f / c
  std::vector<double> reflectance;       // [material]
  std::vector<int> part_offset;          // [actor]: global index of its first part
  BucketMotion camera;                   // this bucket's
  std::vector<BucketMotion> parts;       // this bucket's, [global part index]
  core::KeyHash samples_key, noise_key;  // kPixelSamples and kSensorNoise keys of this frame
  mutable std::atomic<int64_t> primary{0}, edges{0}, predicted{0};
  std::vector<scenes::Ray>* ray_log = nullptr;  // ToFRenderStats::ray_log
  // Footprint directions (camera frame) and LED intensities [pixel x spp], the same in every
  // bucket: set by a pixel's first Footprint of the frame (footprint_ready), when cached.
  Vec3* footprint_dir = nullptr;
  double* footprint_led = nullptr;
  uint8_t* footprint_ready = nullptr;  // [pixel]
  mutable std::mutex log_mutex;

  void Log(const scenes::Ray* rays, int count) const {
    if (ray_log == nullptr) return;
    const std::lock_guard<std::mutex> lock(log_mutex);
    ray_log->insert(ray_log->end(), rays, rays + count);
  }

  // core::HashKey({seed, stream, frame, sensor, pixel, sample, dim}), from the frame's prefix for
  // the two streams the camera uses.
  uint64_t Key(uint64_t stream, uint64_t pixel, uint64_t sample, uint64_t dim) const {
    if (stream == static_cast<uint64_t>(core::Stream::kPixelSamples)) {
      return samples_key.Then(pixel).Then(sample).Then(dim).value();
    }
    if (stream == static_cast<uint64_t>(core::Stream::kSensorNoise)) {
      return noise_key.Then(pixel).Then(sample).Then(dim).value();
    }
    return core::HashKey({exposure.seed, stream, static_cast<uint64_t>(exposure.frame_index),
                          exposure.sensor_id, pixel, sample, dim});
  }
  double Uniform(uint64_t pixel, uint64_t sample, uint64_t dim) const {
    return samples_key.Then(pixel).Then(sample).Then(dim).Uniform();
  }

  // Nearest hits of a batch, one rtcIntersect1 each: with motion blur Embree 3.13.5's coherent
  // rtcIntersect16 missed a wall that rtcIntersect1 hits (all 16 corner rays of a tile, bucket 2
  // of ToFCameraTest.MovingCameraMatchesBruteForceWithFewerRays), and its incoherent kernel was
  // slower than single rays in the tunnel (3.1 against 4.7 frames/s in BM_ToFMist).
  void Trace(const scenes::Ray* rays, int count, scenes::RayHit* hits) const {
    for (int i = 0; i < count; ++i) hits[i] = scene.Intersect(rays[i]);
  }

  scenes::Ray MakeRay(const Vec3& dir_C, float time) const {
    return MakeRay(camera.At(time), dir_C, time);
  }
  // The ray along dir_C from camera pose X, at ray time `time`.
  scenes::Ray MakeRay(const Transform& X, const Vec3& dir_C, float time) const {
    scenes::Ray r;
    r.origin_W = X.translation().cast<float>();
    r.direction_W = (X.linear() * dir_C).normalized().cast<float>();
    r.t_near = 0;
    r.t_far = static_cast<float>(P.max_range_m);
    r.time = time;
    return r;
  }

  // The light one ray brings back (`intensity`: the LED's towards the ray): Lambertian return rho
  // cos / (pi r^2) I xi T^2 with phase k r, the medium's backscatter along the ray (unless
  // `backscatter` is false: the caller adds it), and the ambient light the surface reflects.
  Light Shade(const scenes::Ray& ray, double intensity, const scenes::RayHit& h,
              bool backscatter = true, cd* surface = nullptr) const {
    Light s;
    if (surface != nullptr) *surface = 0;
    const Vec3 o = ray.origin_W.cast<double>(), d = ray.direction_W.cast<double>();
    const double end = h.Hit() ? h.distance_m : P.max_range_m;
    if (backscatter && !medium.empty()) {
      const HomogeneousBackscatterTable& table = cam.backscatter_table();
      const Backscatter bs =
          table.valid() && end <= table.max_range_m()
              ? table.At(end)
              : medium.BackscatterAlong(o, d, end, k_w, P.led_overlap_distance_m, kBackscatterTol);
      s.n += intensity * bs.dc;
      s.z += intensity * bs.phasor;
    }
    if (!h.Hit()) return s;
    const double r = h.distance_m;
    const double cos_s = std::abs(static_cast<double>(h.normal_W.cast<double>().dot(d)));
    const double rho = reflectance[h.material];
    const double t = medium.empty() ? 1.0 : medium.Transmittance(o, d, 0.0, r);
    const double L = rho / core::kPi * intensity * cos_s / (r * r) *
                     NearFieldOverlap(r, P.led_overlap_distance_m) * t * t;
    s.n += L;
    const cd z = std::polar(L, k_w * r);
    s.z += z;
    s.amb += rho * P.ambient_irradiance_w_m2 / core::kPi * t;
    if (surface != nullptr) *surface = z;
    return s;
  }

  // Traces the rays along dirs_C[0..count) at ray times times[0..count) in batches of kPacket
  // and shades them (intensity: the LED's towards each), summing into *sum. With `ends`, the
  // backscatter is left out and ends[i] receives the range ray i's backscatter runs to.
  void TraceAndShade(const Vec3* dirs_C, const float* times, const double* intensity, int count,
                     Light* sum, double* ends = nullptr) const {
    scenes::Ray rays[kPacket];
    scenes::RayHit hits[kPacket];
    for (int b = 0; b < count; b += kPacket) {
      const int c = std::min(kPacket, count - b);
      for (int i = 0; i < c; ++i) rays[i] = MakeRay(dirs_C[b + i], times[b + i]);
      Trace(rays, c, hits);
      Log(rays, c);
      for (int i = 0; i < c; ++i) {
        *sum += Shade(rays[i], intensity[b + i], hits[i], ends == nullptr);
        if (ends != nullptr) ends[b + i] = hits[i].Hit() ? hits[i].distance_m : P.max_range_m;
      }
    }
  }

  // Mean light over the pixel's n x n jittered strata. Sub-pixel positions depend on the pixel
  // only (the same for every bucket); ray times are stratified per bucket by a keyed permutation.
  Light Footprint(int p, int bucket) const {
    const int spp = P.samples_per_pixel;
    const int n = static_cast<int>(std::lround(std::sqrt(spp)));
    const int u = p % W, v = p / W;
    Vec3 own_dirs[256];
    double own_intensity[256];
    const bool cached = footprint_ready != nullptr;
    Vec3* dirs = cached ? footprint_dir + static_cast<std::size_t>(p) * spp : own_dirs;
    double* intensity = cached ? footprint_led + static_cast<std::size_t>(p) * spp : own_intensity;
    if (!cached || !footprint_ready[p]) {
      for (int j = 0; j < spp; ++j) {
        dirs[j] = centre_dir_C[p];
        if (spp > 1) {
          const int sx = j % n, sy = j / n;
          dirs[j] = P.intrinsics.RayDirection(core::Vec2(u - 0.5 + (sx + Uniform(p, j, 0)) / n,
                                                         v - 0.5 + (sy + Uniform(p, j, 1)) / n));
        }
        intensity[j] = cam.LedIntensity_w_sr(dirs[j].z());
      }
      if (cached) footprint_ready[p] = 1;
    }
    int perm[256];
    for (int j = 0; j < spp; ++j) perm[j] = j;
    core::Rng rng(Key(static_cast<uint64_t>(core::Stream::kPixelSamples), p, 0, 100 + bucket));
    for (int j = spp - 1; j > 0; --j) std::swap(perm[j], perm[rng.Below(j + 1)]);
    float times[256];
    for (int j = 0; j < spp; ++j) {
      times[j] = static_cast<float>((perm[j] + Uniform(p, j, 2 + bucket)) / spp);
    }
    Light sum;
    // Local media: the footprint rays share one backscatter quadrature along the pixel-centre
    // ray at mid-bucket, run to every ray's range (their directions differ by less than a pixel,
    // 4 mrad for the SR4000, against clouds of decimetres). Homogeneous media use the table.
    const bool shared = spp > 1 && !medium.empty() && !cam.backscatter_table().valid();
    double ends[256];
    TraceAndShade(dirs, times, intensity, spp, &sum, shared ? ends : nullptr);
    if (shared) {
      Backscatter bs[256];
      const scenes::Ray c = MakeRay(camera.AtCornerTime(), centre_dir_C[p], kCornerTime);
      medium.BackscatterQuadratureToRanges(c.origin_W.cast<double>(), c.direction_W.cast<double>(),
                                           ends, spp, k_w, P.led_overlap_distance_m,
                                           kBackscatterTol, bs);
      for (int j = 0; j < spp; ++j) {
        sum.n += intensity[j] * bs[j].dc;
        sum.z += intensity[j] * bs[j].phasor;
      }
    }
    return sum * (1.0 / spp);
  }

  // The ray of footprint corner c at mid-bucket: for motion linear over the bucket the range at
  // mid-time is the bucket's mean range (a random time per corner scattered the mean of four
  // corners by a quarter of the within-bucket range change); edges that sweep over a pixel within
  // the bucket are caught by Render's sweep test.
  scenes::Ray CornerRay(int c) const {
    return MakeRay(camera.AtCornerTime(), corner_dir_C[c], kCornerTime);
  }

  // The pose of the rigid part a corner hit at ray time t of this bucket (statics: identity).
  Transform PartAt(int part, float time) const {
    return part < 0 ? Transform::Identity() : parts[part].At(time);
  }
  // The same at kCornerTime, and its inverse, from the bucket's cache.
  const Transform& PartAtCornerTime(int part) const {
    return part < 0 ? identity : parts[part].AtCornerTime();
  }
  const Transform& PartInverseAtCornerTime(int part) const {
    return part < 0 ? identity_inverse : parts[part].InverseAtCornerTime();
  }
  const Transform identity = Transform::Identity();
  const Transform identity_inverse = Transform::Identity().inverse();

  // The global part index of a hit (-1: static geometry).
  int PartOf(const scenes::RayHit& h) const {
    return h.actor < 0 ? -1 : part_offset[h.actor] + h.part;
  }

  // Shades a corner from its ray (CornerRay: at kCornerTime) and hit on `part`, and records where
  // it hit in the part's frame.
  void SetCorner(int c, const scenes::Ray& ray, const scenes::RayHit& h, int part,
                 Corner* out) const {
    out->hit = h.Hit();
    out->instance = h.instance_id;
    out->material = h.material;
    out->part = part;
    out->r = h.distance_m;
    out->n_W = h.normal_W;
    out->d_W = ray.direction_W.cast<double>();
    out->p_W = Vec3::Zero();
    if (out->hit) {
      out->p_W = ray.origin_W.cast<double>() + static_cast<double>(h.distance_m) * out->d_W;
      const Transform& X_SW = PartInverseAtCornerTime(out->part);
      out->p_S = X_SW * out->p_W;
      out->n_S = X_SW.linear() * h.normal_W.cast<double>();
    }
    out->light = Shade(ray, corner_led_w_sr[c], h, true, &out->surface);
    out->surface_abs = std::abs(out->surface);
  }

  // Traces the corners listed, 16 consecutive entries per batch.
  void TraceCorners(const std::vector<int>& list, std::vector<Corner>* corners) const {
    const int64_t batches = (static_cast<int64_t>(list.size()) + kPacket - 1) / kPacket;
    core::ParallelFor(batches, 8, threads, [&](int64_t b, int64_t e) {
      scenes::Ray rays[kPacket];
      scenes::RayHit hits[kPacket];
      for (int64_t t = b; t < e; ++t) {
        const int64_t first = t * kPacket;
        const int count =
            static_cast<int>(std::min<int64_t>(kPacket, static_cast<int64_t>(list.size()) - first));
        for (int i = 0; i < count; ++i) rays[i] = CornerRay(list[first + i]);
        Trace(rays, count, hits);
        Log(rays, count);
        for (int i = 0; i < count; ++i) {
          SetCorner(list[first + i], rays[i], hits[i], PartOf(hits[i]),
                    &(*corners)[list[first + i]]);
        }
      }
    });
    primary += static_cast<int64_t>(list.size());
  }

  // The phase noise sigma_phi = sqrt(B + s_r^2) / (sqrt2 A) of pixel p with light l, abs_z = |l.z|
  // (ambient of the lamps not included: they only add noise).
  double PhaseSigma(int p, const Light& l, double abs_z) const {
    const double A = electrons[p] * 0.5 * P.demodulation_contrast * abs_z;
    const double B = electrons[p] * 0.5 * (l.n + l.amb);
    if (!(A > 0)) return std::numeric_limits<double>::infinity();
    return std::sqrt(B + P.read_noise_e * P.read_noise_e) / (std::sqrt(2.0) * A);
  }

  // Corners a and b on one surface: how far b's range is from where b's ray meets a's tangent
  // plane (0 on a plane; a step or kink between them shows as its size).
  static double TangentMismatch(const Corner& a, const Corner& b) {
    const Vec3 n = a.n_W.cast<double>();
    const double denom = n.dot(b.d_W);
    if (std::abs(denom) < 1e-9) return std::numeric_limits<double>::infinity();
    const Vec3 o_b = b.p_W - b.r * b.d_W;
    return std::abs(b.r - n.dot(a.p_W - o_b) / denom);
  }

  // Is the mean of the four corners within the noise of the footprint integral (the bound of
  // kNoiseFraction)? `patch` receives whether they are one continuous surface of one rigid part
  // (what bucket reuse interpolates).
  bool Smooth(int p, const Corner* c[4], bool* patch) const {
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
    const double z = std::abs(mean.z);
    const double budget = kNoiseFraction * PhaseSigma(p, mean, z);
    if (!(z > 0)) return false;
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
          m = std::max(
              {m, TangentMismatch(*c[e[0]], *c[e[1]]), TangentMismatch(*c[e[1]], *c[e[0]])});
        }
        const double rho_w = (w_hi - w_lo) / (w_hi + w_lo);
        const double bound = rho_w * kdr + k_w * (hi - lo) * (hi - lo) / (6 * lo) +
                             kdr * kdr * kdr / 24 + kdr * kdr / 8 + 0.5 * k_w * m;
        if (bound * std::abs(s) <= budget * z) {
          *patch = true;
          return true;
        }
      }
    }
    double diameter = 0;
    for (int i = 0; i < 4; ++i) {
      for (int j = i + 1; j < 4; ++j) {
        diameter = std::max(diameter, std::abs(c[i]->light.z - c[j]->light.z));
      }
    }
    return diameter <= budget * z;
  }

  // The image flow of corner c from bucket 0 to this bucket, px: where the point bucket 0's
  // corner ray hit, moved with its part, projects at this bucket's corner ray time, less the
  // corner's own position (0 for a miss). False when that point is behind the camera.
  bool Flow(const Corner& c0, int c, core::Vec2* flow) const {
    *flow = core::Vec2::Zero();
    if (!c0.hit) return true;
    const Vec3 p_W = PartAtCornerTime(c0.part) * c0.p_S;
    const Transform& X = camera.AtCornerTime();
    const Vec3 p_C = X.linear().transpose() * (p_W - X.translation());
    core::Vec2 px;
    if (p_C.z() <= 0 || !P.intrinsics.Project(p_C, &px)) return false;
    *flow = px - core::Vec2(c % (W + 1) - 0.5, c / (W + 1) - 0.5);
    return true;
  }

  // How far corner c's hit point moves in the image over this bucket's integration, px.
  double SweepFlow(const Corner& c) const {
    if (!c.hit) return 0;
    core::Vec2 px[2];
    for (int t = 0; t < 2; ++t) {
      const Transform X = camera.At(static_cast<double>(t));
      const Vec3 p_C = X.linear().transpose() *
                       (PartAt(c.part, static_cast<float>(t)) * c.p_S - X.translation());
      if (p_C.z() <= 0 || !P.intrinsics.Project(p_C, &px[t])) {
        return std::numeric_limits<double>::infinity();
      }
    }
    return (px[1] - px[0]).norm();
  }

  // Predicts corner c's return in this bucket from bucket 0's corners c0 and its `flow` (Flow,
  // which returned true): its ray meets one of the two triangles of a bucket-0 pixel around the
  // corner's flow source that was one continuous surface away from any occlusion change
  // (`usable`), moved rigidly to the ray's time; a miss stays a miss. False: not predictable (the
  // caller traces it).
  bool Predict(const std::vector<Corner>& c0, const std::vector<uint8_t>& usable,
               const core::Vec2& flow, int c, Corner* out) const {
    const scenes::Ray ray = CornerRay(c);
    scenes::RayHit h;
    if (!c0[c].hit) {
      SetCorner(c, ray, h, -1, out);
      return true;
    }
    const core::Vec2 source = core::Vec2(c % (W + 1), c / (W + 1)) - flow;
    const int qu = static_cast<int>(std::floor(source.x())),
              qv = static_cast<int>(std::floor(source.y()));
    const Vec3 o = ray.origin_W.cast<double>(), d = ray.direction_W.cast<double>();
    const Transform& X = PartAtCornerTime(c0[c].part);
    static constexpr int kOrder[9][2] = {{0, 0},   {-1, 0}, {1, 0},  {0, -1}, {0, 1},
                                         {-1, -1}, {1, -1}, {-1, 1}, {1, 1}};
    for (const auto& step : kOrder) {
      const int u = qu + step[0], v = qv + step[1];
      if (u < 0 || v < 0 || u >= W || v >= H || !usable[v * W + u]) continue;
      const int q[4] = {v * (W + 1) + u, v * (W + 1) + u + 1, (v + 1) * (W + 1) + u,
                        (v + 1) * (W + 1) + u + 1};
      if (c0[q[0]].part != c0[c].part) continue;
      static constexpr int kTriangles[2][3] = {{0, 1, 3}, {0, 3, 2}};
      for (const auto& tri : kTriangles) {
        const Vec3 a = X * c0[q[tri[0]]].p_S, b = X * c0[q[tri[1]]].p_S, e = X * c0[q[tri[2]]].p_S;
        // Moeller-Trumbore.
        const Vec3 e1 = b - a, e2 = e - a, pv = d.cross(e2);
        const double det = e1.dot(pv);
        if (std::abs(det) < 1e-14) continue;
        const Vec3 tv = o - a;
        const double bu = tv.dot(pv) / det;
        const Vec3 qv3 = tv.cross(e1);
        const double bv = d.dot(qv3) / det;
        if (bu < 0 || bv < 0 || bu + bv > 1) continue;
        const double t = e2.dot(qv3) / det;
        if (!(t > 0 && t < ray.t_far)) continue;
        // The normal of the triangle corner nearest the hit (the facet the hit most likely lies
        // on).
        const double bw = 1 - bu - bv;
        const int nearest = bw >= bu && bw >= bv ? tri[0] : bu >= bv ? tri[1] : tri[2];
        const Corner& n = c0[q[nearest]];
        h.distance_m = static_cast<float>(t);
        h.normal_W = (X.linear() * n.n_S).cast<float>();
        h.material = n.material;
        h.instance_id = n.instance;
        SetCorner(c, ray, h, c0[c].part, out);
        return true;
      }
    }
    return false;
  }

  // One diffuse bounce (LED -> x2 -> x1 -> camera) for the pixel-centre ray: cosine-weighted
  // bounce rays from x1 and a shadow ray from x2 back to the LED (at the camera centre).
  // The radiance of x1 lit by x2 is rho1 * mean(L2) (cosine-weighted estimator of E1 / pi).
  Light Multipath(int p, int bucket) const {
    Light out;
    const scenes::Ray ray = MakeRay(centre_dir_C[p], 0.5f);
    const scenes::RayHit h1 = scene.Intersect(ray);
    Log(&ray, 1);
    int64_t rays = 1;
    if (h1.Hit()) {
      const Vec3 c = ray.origin_W.cast<double>(), d = ray.direction_W.cast<double>();
      const double r1 = h1.distance_m;
      const Vec3 x1 = c + r1 * d;
      Vec3 n1 = h1.normal_W.cast<double>();
      if (n1.dot(d) > 0) n1 = -n1;
      const double rho1 = reflectance[h1.material];
      const int m = P.multipath_samples;
      const double eps = 1e-4 * std::max(1.0, r1);
      const uint64_t key_px = static_cast<uint64_t>(W) * H * 4 + p;  // disjoint from footprints
      const Vec3 o1 = x1 + eps * n1;
      scenes::RayQueryOptions incoherent;
      incoherent.coherent = false;
      // Bounce rays in packets of 16, then the shadow rays of those that hit, in the same order.
      for (int j0 = 0; j0 < m; j0 += kPacket) {
        const int count = std::min(kPacket, m - j0);
        scenes::Ray bounce[kPacket], shadow[kPacket];
        scenes::RayHit h2[kPacket], hs[kPacket];
        Vec3 w[kPacket], to_cam[kPacket];
        double r2[kPacket];
        int lit[kPacket];  // bounce index of each shadow ray
        for (int i = 0; i < count; ++i) {
          const int j = j0 + i;
          w[i] = CosineHemisphere(n1, Uniform(key_px, j, 10 + 2 * bucket),
                                  Uniform(key_px, j, 11 + 2 * bucket));
          bounce[i].origin_W = o1.cast<float>();
          bounce[i].direction_W = w[i].cast<float>();
          bounce[i].t_far = static_cast<float>(P.max_range_m);
          bounce[i].time = 0.5f;
        }
        scene.Intersect16(bounce, count, h2, incoherent);
        Log(bounce, count);
        rays += count;
        int n_shadow = 0;
        for (int i = 0; i < count; ++i) {
          if (!h2[i].Hit()) continue;
          const Vec3 x2 = o1 + h2[i].distance_m * w[i];
          to_cam[i] = c - x2;
          r2[i] = to_cam[i].norm();
          to_cam[i] /= r2[i];
          scenes::Ray& sh = shadow[n_shadow];
          sh.origin_W = ray.origin_W;
          sh.direction_W = (-to_cam[i]).cast<float>();
          sh.t_far = static_cast<float>(r2[i] * (1 - 1e-4));
          sh.time = 0.5f;
          lit[n_shadow++] = i;
        }
        if (n_shadow == 0) continue;
        scene.Intersect16(shadow, n_shadow, hs, incoherent);
        Log(shadow, n_shadow);
        rays += n_shadow;
        for (int s = 0; s < n_shadow; ++s) {
          if (hs[s].Hit()) continue;  // x2 not lit by the LED
          const int i = lit[s];
          const double cos2 = std::abs(h2[i].normal_W.cast<double>().dot(to_cam[i]));
          const Vec3 led_dir_C = camera.begin().linear().transpose() * (-to_cam[i]);
          const double e2 = cam.LedIntensity_w_sr(led_dir_C.z()) * cos2 / (r2[i] * r2[i]) *
                            NearFieldOverlap(r2[i], P.led_overlap_distance_m);
          const double path = r1 + h2[i].distance_m + r2[i];
          double t = 1;
          if (!medium.empty()) {
            t = medium.Transmittance(c, d, 0, r1) *
                medium.Transmittance(x1, w[i], 0, h2[i].distance_m) *
                medium.Transmittance(c, -to_cam[i], 0, r2[i]);
          }
          const double L = rho1 * reflectance[h2[i].material] / core::kPi * e2 * t / m;
          out.n += L;
          out.z += std::polar(L, 0.5 * k_w * path);  // phase 2 pi f L / c
        }
      }
    }
    multipath_count += rays;
    return out;
  }
  mutable std::atomic<int64_t> multipath_count{0};

  // The lamps' share of `amb` for pixels p0 .. p0 + count - 1 (count <= 16): their irradiance on
  // the surface each pixel sees at bucket 0 (ray time 0 of the scene's current pose), times
  // rho T / pi as in Shade. A pixel that is one continuous surface (`patch`) takes the centroid of
  // its corner hits and their mean normal (the irradiance changes by < 1 % across a footprint, by
  // far less over the centroid's offset from the centre ray); the others trace the centre ray.
  // Each lamp that can add more than kLampCutoff_w_m2 gets a shadow ray, one batch per lamp,
  // unless half its unshadowed share of the offset B fits in what is left of the pixel's budget
  // kNoiseFraction sigma_B, sigma_B = sqrt(B + s_r^2) / 2 the offset's noise (B from `light0`,
  // bucket 0's light without lamps): then it counts half lit, wrong by at most that half. Lamps
  // never move the phase. The path lamp -> surface is attenuated by the medium (light it scatters
  // into the view is not modelled).
  void LampAmbient(int p0, int count, const std::vector<Corner>& corners,
                   const std::vector<uint8_t>& patch, const std::vector<Light>& light0,
                   const std::vector<scenes::NirLamp>& lamps, double* amb) const {
    struct Surface {
      bool hit = false;
      Vec3 x = Vec3::Zero(), n = Vec3::Zero(), o = Vec3::Zero(), d = Vec3::Zero();
      double r = 0, E = 0;
      double per_irradiance_e = 0;  // offset electrons per W/m^2 of lamp irradiance
      double budget_e = 0;          // what is left of kNoiseFraction sigma_B
      int material = -1;
    } surf[kPacket];
    scenes::Ray rays[kPacket];
    scenes::RayHit hits[kPacket];
    int traced[kPacket], n_traced = 0;
    for (int i = 0; i < count; ++i) {
      const int p = p0 + i, u = p % W, v = p / W;
      if (!patch[p]) {
        rays[n_traced] = MakeRay(centre_dir_C[p], 0.0f);
        traced[n_traced++] = i;
        continue;
      }
      Surface& s = surf[i];
      for (int c : {v * (W + 1) + u, v * (W + 1) + u + 1, (v + 1) * (W + 1) + u,
                    (v + 1) * (W + 1) + u + 1}) {
        const Corner& k = corners[c];
        const Vec3 n = k.n_W.cast<double>();
        s.x += 0.25 * k.p_W;
        s.n += n.dot(k.d_W) > 0 ? -n : n;
        s.material = k.material;
      }
      s.hit = true;
      s.n.normalize();
      s.o = camera.begin().translation();
      s.r = (s.x - s.o).norm();
      s.d = (s.x - s.o) / s.r;
    }
    if (n_traced > 0) {
      Trace(rays, n_traced, hits);
      Log(rays, n_traced);
      lamp_count += n_traced;
      for (int t = 0; t < n_traced; ++t) {
        const scenes::RayHit& h = hits[t];
        if (!h.Hit()) continue;
        Surface& s = surf[traced[t]];
        s.hit = true;
        s.o = rays[t].origin_W.cast<double>();
        s.d = rays[t].direction_W.cast<double>();
        s.r = h.distance_m;
        s.x = s.o + s.r * s.d;
        s.n = h.normal_W.cast<double>();
        if (s.n.dot(s.d) > 0) s.n = -s.n;  // the side the camera sees
        s.material = h.material;
      }
    }
    for (int i = 0; i < count; ++i) {
      Surface& s = surf[i];
      if (!s.hit) continue;
      const int p = p0 + i;
      const double t = medium.empty() ? 1.0 : medium.Transmittance(s.o, s.d, 0.0, s.r);
      s.per_irradiance_e = electrons[p] * 0.5 * reflectance[s.material] / core::kPi * t;
      const double B = electrons[p] * 0.5 * (light0[p].n + light0[p].amb);
      s.budget_e = kNoiseFraction * 0.5 * std::sqrt(B + P.read_noise_e * P.read_noise_e);
    }
    for (const scenes::NirLamp& lamp : lamps) {
      double e[kPacket], dist[kPacket];
      Vec3 to[kPacket];
      int lit[kPacket], n_shadow = 0;
      for (int i = 0; i < count; ++i) {
        const Surface& s = surf[i];
        if (!s.hit) continue;
        to[i] = lamp.position_m - s.x;
        dist[i] = to[i].norm();
        to[i] /= dist[i];
        const double cos_s = s.n.dot(to[i]);
        if (!(dist[i] > 1e-3 && cos_s > 0)) continue;
        e[i] = lamp.IntensityTowards(-to[i]) * cos_s / (dist[i] * dist[i]);
        if (e[i] < kLampCutoff_w_m2) continue;
        const double t_lamp = medium.empty() ? 1.0 : medium.Transmittance(s.x, to[i], 0.0, dist[i]);
        e[i] *= t_lamp;
        const double half_e = 0.5 * e[i] * s.per_irradiance_e;
        if (half_e <= s.budget_e) {
          surf[i].budget_e -= half_e;
          surf[i].E += 0.5 * e[i];
          continue;
        }
        scenes::Ray& shadow = rays[n_shadow];
        shadow = scenes::Ray();
        shadow.origin_W = (s.x + 1e-3 * s.n).cast<float>();
        shadow.direction_W = to[i].cast<float>();
        shadow.t_far = static_cast<float>(dist[i] - 2e-3);
        lit[n_shadow++] = i;
      }
      if (n_shadow == 0) continue;
      Trace(rays, n_shadow, hits);
      Log(rays, n_shadow);
      lamp_count += n_shadow;
      for (int t = 0; t < n_shadow; ++t) {
        if (hits[t].Hit()) continue;
        surf[lit[t]].E += e[lit[t]];
      }
    }
    for (int i = 0; i < count; ++i) {
      const Surface& s = surf[i];
      amb[i] = 0;
      if (s.E == 0) continue;
      const double t = medium.empty() ? 1.0 : medium.Transmittance(s.o, s.d, 0.0, s.r);
      amb[i] = reflectance[s.material] * s.E / core::kPi * t;
    }
  }
  mutable std::atomic<int64_t> lamp_count{0};
};

// Per-thread frame buffers (~7 MB for the SR4000), kept between frames: allocating them afresh
// costs page faults on every frame. Render describes each.
struct FrameBuffers {
  std::vector<Light> light[4];   // [bucket]: H x W
  std::vector<Corner> corners0;  // (H + 1) x (W + 1), bucket 0's
  std::vector<Corner> corners;   // (H + 1) x (W + 1), a later bucket's
  std::vector<uint8_t> dynamic, patch, smooth, demote, usable;  // H x W
  std::vector<double> lamp_amb, sweep, noise_bound;             // H x W
  std::vector<uint8_t> need, flow_ok, trace;                    // (H + 1) x (W + 1)
  std::vector<core::Vec2> flow;                                 // (H + 1) x (W + 1)
  std::vector<int> traced, sampled, tiled;                      // pixel or corner lists
  std::vector<Vec3> footprint_dir;                              // FrameRenderer's
  std::vector<double> footprint_led;
  std::vector<uint8_t> footprint_ready;
};
FrameBuffers& ThreadFrameBuffers() {
  static thread_local FrameBuffers buffers;
  return buffers;
}

}  // namespace

void ToFCamera::Render(const scenes::World& world, scenes::RayScene* scene,
                       const scenes::PoseSource& poses, const CameraPoseFn& X_WC,
                       const ToFExposure& exposure, int threads, core::ToFFrame* out,
                       ToFRenderStats* stats) const {
  const int W = params_.intrinsics.width, H = params_.intrinsics.height;
  const int n_pix = W * H;
  FrameRenderer R(*this, medium_, world, *scene, corner_dir_C_, centre_dir_C_, corner_led_w_sr_,
                  pixel_electrons_, exposure, threads);
  if (stats != nullptr) R.ray_log = stats->ray_log;

  // Poses and camera at the ends of each bucket's integration.
  std::vector<scenes::WorldPose> pose_b(4), pose_e(4);
  std::vector<Transform> cam_b(4), cam_e(4);
  for (int k = 0; k < 4; ++k) {
    const double tb = exposure.start_s + BucketOffset_s(k);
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
  FrameBuffers& buffers = ThreadFrameBuffers();
  std::vector<uint8_t>& dynamic = buffers.dynamic;
  dynamic.assign(n_pix, camera_static ? 0 : 1);
  if (adaptive && camera_static) {
    for (std::size_t a = 0; a < world.actors.size(); ++a) {
      scenes::Bounds box;
      bool moved = false;
      double disp = 0;
      const scenes::Actor& actor = world.actors[a];
      for (std::size_t p = 0; p < actor.parts.size(); ++p) {
        const scenes::Bounds lb = actor.parts[p].mesh.ComputeBounds();
        if (lb.Empty()) continue;
        const Transform& X0 = pose_b[0].X_WP.at(a).at(p);
        for (int k = 0; k < 4; ++k) {
          const Transform& Xb = pose_b[k].X_WP.at(a).at(p);
          const Transform& Xe = pose_e[k].X_WP.at(a).at(p);
          moved = moved || !SameTransform(Xb, X0) || !SameTransform(Xe, X0);
          for (int c = 0; c < 8; ++c) {
            const Vec3 corner((c & 1) ? lb.hi.x() : lb.lo.x(), (c & 2) ? lb.hi.y() : lb.lo.y(),
                              (c & 4) ? lb.hi.z() : lb.lo.z());
            box.Extend(Xb * corner);
            box.Extend(Xe * corner);
            disp = std::max(disp, (Xe * corner - Xb * corner).norm());
          }
        }
      }
      if (!moved || box.Empty()) continue;
      const double margin = 0.25 * disp + 0.01;
      box.lo -= Vec3::Constant(margin);
      box.hi += Vec3::Constant(margin);
      const Transform X_CW = cam_b[0].inverse();
      double u0 = 1e300, u1 = -1e300, v0 = 1e300, v1 = -1e300;
      bool behind = false;
      for (int c = 0; c < 8; ++c) {
        const Vec3 p_W((c & 1) ? box.hi.x() : box.lo.x(), (c & 2) ? box.hi.y() : box.lo.y(),
                       (c & 4) ? box.hi.z() : box.lo.z());
        const Vec3 p_C = X_CW * p_W;
        core::Vec2 px;
        if (p_C.z() < 0.05 || !params_.intrinsics.Project(p_C, &px)) {
          behind = true;
          break;
        }
        u0 = std::min(u0, px.x());
        u1 = std::max(u1, px.x());
        v0 = std::min(v0, px.y());
        v1 = std::max(v1, px.y());
      }
      const int iu0 = behind ? 0 : std::max(0, static_cast<int>(std::floor(u0)) - 2);
      const int iu1 = behind ? W - 1 : std::min(W - 1, static_cast<int>(std::ceil(u1)) + 2);
      const int iv0 = behind ? 0 : std::max(0, static_cast<int>(std::floor(v0)) - 2);
      const int iv1 = behind ? H - 1 : std::min(H - 1, static_cast<int>(std::ceil(v1)) + 2);
      for (int v = iv0; v <= iv1; ++v) {
        for (int u = iu0; u <= iu1; ++u) dynamic[v * W + u] = 1;
      }
    }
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

  for (int k = 0; k < 4; ++k) {
    scene->SetPose(pose_b[k], &pose_e[k]);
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
        R.TraceCorners(tile_order(need), &corners0);
      } else {
        // Later buckets: the flow of each corner's bucket-0 hit, px.
        std::vector<core::Vec2>& flow = buffers.flow;
        flow.assign(n_corners, core::Vec2::Zero());
        std::vector<uint8_t>& flow_ok = buffers.flow_ok;
        flow_ok.assign(n_corners, 1);
        core::ParallelFor(n_corners, 1024, threads, [&](int64_t b, int64_t e) {
          for (int64_t c = b; c < e; ++c) {
            if (need[c]) flow_ok[c] = R.Flow(corners0[c], static_cast<int>(c), &flow[c]);
          }
        });
        // Occlusion changes only where bucket 0 saw no continuous surface, and moves there by
        // the flow of the nearer side relative to the farther one: the pixels within that
        // relative flow (+ kReuseMargin_px) of such a pixel are not used for prediction (the
        // flow of a miss is unknown: the hits' own flow then).
        std::vector<uint8_t>& usable = buffers.usable;
        usable = patch;
        for (int p = 0; p < n_pix; ++p) {
          if (patch[p]) continue;
          const int u = p % W, v = p / W;
          const int q[4] = {v * CW + u, v * CW + u + 1, (v + 1) * CW + u, (v + 1) * CW + u + 1};
          if (!corners0[q[0]].hit && !corners0[q[1]].hit && !corners0[q[2]].hit &&
              !corners0[q[3]].hit) {
            continue;  // nothing to occlude
          }
          double relative = 0;
          bool all = true;
          for (int a = 0; a < 4; ++a) {
            all = all && corners0[q[a]].hit && flow_ok[q[a]];
            for (int b = a + 1; b < 4; ++b) {
              relative = std::max(relative, (flow[q[a]] - flow[q[b]]).norm());
            }
          }
          if (!all) {
            for (int a : q) relative = std::max(relative, flow_ok[a] ? flow[a].norm() : W + H);
          }
          const int r =
              static_cast<int>(std::ceil(std::min<double>(relative + kReuseMargin_px, W + H)));
          for (int y = std::max(0, v - r); y <= std::min(H - 1, v + r); ++y) {
            for (int x = std::max(0, u - r); x <= std::min(W - 1, u + r); ++x)
              usable[y * W + x] = 0;
          }
        }
        // Predict the corners off the border band (objects entering the view from outside are
        // unknown to bucket 0); what cannot be predicted is traced.
        std::vector<uint8_t>& trace = buffers.trace;
        trace.assign(n_corners, 0);
        core::ParallelFor(n_corners, 256, threads, [&](int64_t b, int64_t e) {
          int64_t predicted_hits = 0;
          for (int64_t c = b; c < e; ++c) {
            if (!need[c]) continue;
            const int i = static_cast<int>(c % CW), j = static_cast<int>(c / CW);
            const bool border = std::min({i, j, W - i, H - j}) < kBorderBand_px;
            if (border || !flow_ok[c] ||
                !R.Predict(corners0, usable, flow[c], static_cast<int>(c), &corners[c])) {
              trace[c] = 1;
            } else if (corners0[c].hit) {
              ++predicted_hits;
            }
          }
          R.predicted += predicted_hits;
        });
        R.TraceCorners(tile_order(trace), &corners);
      }
      // Smooth pixels take the mean of their corners; the others are supersampled.
      std::vector<uint8_t>& smooth = buffers.smooth;
      smooth.assign(n_pix, 1);
      std::vector<double>& sweep = buffers.sweep;  // of the supersampled pixels' corners, px
      sweep.assign(n_pix, 0);
      // Of the smooth pixels when something moves: kNoiseFraction sigma_phi |Z|, what the sweep
      // test below compares with.
      std::vector<double>& noise_bound = buffers.noise_bound;
      noise_bound.resize(n_pix);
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
              if (smooth[p] && !motion_static[k]) {
                const double z = std::abs(light[k][p].z);
                noise_bound[p] = kNoiseFraction * R.PhaseSigma(p, light[k][p], z) * z;
              }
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
        for (int p : traced) {
          if (smooth[p]) continue;
          const int u = p % W, v = p / W;
          const int q[4] = {v * CW + u, v * CW + u + 1, (v + 1) * CW + u, (v + 1) * CW + u + 1};
          if (!(sweep[p] > 0)) continue;
          const int r = static_cast<int>(std::ceil(std::min<double>(0.5 * sweep[p], W + H)));
          for (int y = std::max(0, v - r); y <= std::min(H - 1, v + r); ++y) {
            for (int x = std::max(0, u - r); x <= std::min(W - 1, u + r); ++x) {
              const int n = y * W + x;
              if (!smooth[n] || demote[n] || (dynamic[n] == 0 && k > 0)) continue;
              const Light& mean = light[k][n];
              double spread = 0;
              for (int a : q)
                spread = std::max(spread, std::abs(bucket_corners[a].light.z - mean.z));
              if (std::min(1.0, sweep[p] / 8) * spread > noise_bound[n]) {
                demote[n] = 1;
              }
            }
          }
        }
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
  out->time_s = exposure.start_s;
  for (int k = 0; k < 4; ++k) out->bucket_start_s[k] = exposure.start_s + BucketOffset_s(k);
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
          electrons = PoissonAt(mean, R.Key(noise_stream, p, k, 0)) +
                      params_.read_noise_e * core::NormalAt(R.Key(noise_stream, p, k, 1));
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
      const double A = 0.5 * std::hypot(x, y);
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

ToFPngImages ToFFrameToPngImages(const core::ToFFrame& frame) {
  const int W = frame.width(), H = frame.height();
  ToFPngImages png;
  auto to_mm = [&](const core::ImageF& m) {
    core::ImageU16 mm(W, H);
    for (std::size_t i = 0; i < m.size(); ++i) {
      const double x = m.data()[i];
      mm.data()[i] = std::isfinite(x) && x > 0
                         ? static_cast<uint16_t>(std::min(65535.0, std::round(x * 1000.0)))
                         : 0;
    }
    return mm;
  };
  png.distance_mm = to_mm(frame.distance_m);
  png.depth_mm = to_mm(frame.depth_m);
  png.amplitude = core::ImageU16(W, H);
  png.confidence = core::ImageU16(W, H);
  const double gain = frame.conversion_gain_e_per_dn;
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      if (!std::isfinite(frame.distance_m.at(u, v))) continue;
      png.amplitude.at(u, v) = static_cast<uint16_t>(
          std::clamp(std::round(frame.amplitude_e.at(u, v) / gain), 1.0, 65535.0));
      png.confidence.at(u, v) = static_cast<uint16_t>(
          std::clamp(std::round(frame.confidence.at(u, v) * 65535.0), 1.0, 65535.0));
    }
  }
  for (int k = 0; k < 4; ++k) {
    png.bucket[k] = core::ImageU16(W, H);
    for (std::size_t i = 0; i < frame.bucket_e[k].size(); ++i) {
      png.bucket[k].data()[i] = static_cast<uint16_t>(
          std::clamp(std::round(frame.bucket_e[k].data()[i] / gain), 0.0, 65535.0));
    }
  }
  return png;
}

void WritePointCloudPly(const core::ToFFrame& frame, std::ostream& out) {
  static_assert(sizeof(float) == 4 && std::numeric_limits<float>::is_iec559);
  const int W = frame.width(), H = frame.height();
  std::vector<float> body;  // x, y, z, amplitude per valid point, in the machine's byte order
  body.reserve(static_cast<std::size_t>(4) * W * H);
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      if (!std::isfinite(frame.distance_m.at(u, v))) continue;
      for (int c = 0; c < 3; ++c) body.push_back(frame.points_C.at(u, v, c));
      body.push_back(frame.amplitude_e.at(u, v));
    }
  }
  const uint16_t probe = 1;
  uint8_t first = 0;
  std::memcpy(&first, &probe, 1);
  if (first != 1) {  // big-endian machine: the file is little-endian
    for (float& f : body) {
      uint32_t b;
      std::memcpy(&b, &f, 4);
      b = (b >> 24) | ((b >> 8) & 0xff00u) | ((b << 8) & 0xff0000u) | (b << 24);
      std::memcpy(&f, &b, 4);
    }
  }
  out << "ply\nformat binary_little_endian 1.0\n"
      << "comment tofir ToF point cloud, camera frame (x right, y down, z forward), metres\n"
      << "element vertex " << body.size() / 4
      << "\nproperty float x\nproperty float y\nproperty float z\n"
      << "property float amplitude\nend_header\n";
  out.write(reinterpret_cast<const char*>(body.data()),
            static_cast<std::streamsize>(body.size() * sizeof(float)));
}

}  // namespace tofir::sensors
