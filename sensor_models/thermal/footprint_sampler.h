// The thermal camera's camera stage (internal to sensor_models/thermal/): pixels to rays and the
// mean radiance over each pixel's footprint. The footprint corners are traced in 4 x 4 tiles;
// each padded pixel then takes the corner mean or is supersampled as the adaptive rule
// (pixel_classifier.h) says: n x n jittered strata traced in packets of 16 rays (kEdge), shaded
// on the corners' bilinear patch without rays (kTexture), or split into four quarters by five
// more rays (kRefine). Brute-force sampling traces every stratum of every pixel.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <vector>

#include "core/math.h"
#include "core/rng.h"
#include "core/scratch_pool.h"
#include "scenes/world/ray_scene.h"
#include "sensor_models/thermal/pixel_classifier.h"
#include "sensor_models/thermal/surface_temperature.h"
#include "sensor_models/thermal/thermal_camera.h"
#include "sensor_models/thermal/thermal_response.h"

namespace tofir::sensors::thermal {

// Rays per Embree packet.
constexpr int kPacket = 16;

using NoiseCachePool = core::ScratchPool<TemperatureNoiseCache>;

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

// Footprint corners of the padded image ((Wp + 1) x (Hp + 1), row-major) along the unit
// directions corner_dir_C, traced in 4 x 4 tiles (one packet each) and shaded.
void TraceCorners(const Response& S, const std::vector<core::Vec3>& corner_dir_C, int corners_w,
                  int corners_h, int threads, NoiseCachePool* caches, std::vector<Corner>* corners);

// The radiance of the padded pixels of one frame.
class FootprintSampler {
 public:
  // centre_dir_C: the unit pixel-centre directions of the padded image (Wp x Hp); margin: the
  // pixels it extends beyond each border.
  FootprintSampler(const Response& S, const PixelClassifier& classifier,
                   const StratumJitter& jitter, const std::vector<core::Vec3>& centre_dir_C,
                   int margin);

  // Every pixel's mean over all its strata (brute force), into radiance (Wp x Hp).
  void SampleAll(int threads, NoiseCachePool* caches, std::vector<double>* radiance) const;
  // Every pixel by the adaptive rule from its four corners, into radiance (Wp x Hp).
  void SampleAdaptive(const std::vector<Corner>& corners, int threads, NoiseCachePool* caches,
                      std::vector<double>* radiance) const;

  // The radiance of padded pixel p with corners c (top left, top right, bottom left, bottom
  // right) by the adaptive rule; counts it in the response's kind counters.
  double AdaptivePixel(int p, const Corner* const c[4], TemperatureNoiseCache* cache) const;
  // Mean radiance over the n x n jittered strata of padded pixel p that fall in the square
  // [x0, x0 + w) x [y0, y0 + w) of the pixel (unit coordinates; the whole pixel by default), in
  // packets of 16 rays; with the square's `corners` (adaptive sampling) samples take the
  // classifier's MirrorEstimate where it holds.
  double Footprint(int p, const Corner* const* corners, TemperatureNoiseCache* cache, double x0 = 0,
                   double y0 = 0, double w = 1) const;
  // The strata of pixel p that fall in the square [x0, x0 + w) x [y0, y0 + w) of the pixel (unit
  // coordinates) on one planar surface patch spanned by that square's corners (c[0] at (x0, y0),
  // c[1] (x0 + w, y0), c[2] (x0, y0 + w), c[3] (x0 + w, y0 + w)): each sample's point is the
  // bilinear blend of the corner points, shaded without a ray (SurfaceRadiance); their mean.
  double TexturePatch(int p, const Corner* const* c, double x0, double y0, double w,
                      TemperatureNoiseCache* cache) const;
  // A kRefine pixel split into four squares by five more rays (its centre and edge midpoints),
  // each square classified as a pixel, one that needs rays tracing the strata that fall in it:
  // the mean of the four (each within the bounds of the rule or the reference's own rays, so
  // their mean too).
  double Refine(int p, const Corner* const c[4], TemperatureNoiseCache* cache) const;

 private:
  // Traces `count` footprint rays as one packet (hits into `hits`) and adds their radiance to
  // *sum.
  void TracePacket(const scenes::Ray* rays, int count, const Corner* const* corners,
                   TemperatureNoiseCache* cache, scenes::RayHit* hits, double* sum) const;

  const Response& S_;
  const PixelClassifier& classifier_;
  const StratumJitter& jitter_;
  const std::vector<core::Vec3>& centre_dir_C_;
  int margin_, padded_w_;
  int spp_, n_strata_;
};

}  // namespace tofir::sensors::thermal
