// What one structured-light pixel ray hit (the camera stage's output, the response stage's
// input), when two such samples see one smooth surface, and how a pixel's random numbers are
// keyed. Inline: every traced ray makes a sample.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/math.h"
#include "core/rng.h"
#include "scenes/world/ray_scene.h"
#include "sensor_models/sensor.h"

namespace tofir::sensors::structured_light {

// Two samples lie on one smooth surface when they hit the same instance and each lies within
// kPlaneTol_m + kPlaneTolRel * r of the other's tangent plane (r its range): the correlation
// window then sees one surface and reports the disparity at the pixel centre.
constexpr double kPlaneTol_m = 1e-3;
constexpr double kPlaneTolRel = 2e-3;

// What one pixel ray hit.
struct Sample {
  bool hit = false;
  uint16_t instance = 0;
  int material = -1;
  double r = 0;                            // range along the ray, m
  core::Vec3 dir_W = core::Vec3::UnitZ();  // unit ray direction
  core::Vec3 p_W = core::Vec3::Zero();     // hit point
  core::Vec3 n_W = core::Vec3::Zero();     // unit normal turned to face the camera
  double cos_c = 0;                        // cosine of the incidence at the camera
};

inline Sample MakeSample(const scenes::Ray& ray, const scenes::RayHit& h) {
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

// True when a and b see one smooth surface (both without a return count as one).
inline bool SameSurface(const Sample& a, const Sample& b) {
  if (a.hit != b.hit) return false;
  if (!a.hit) return true;
  if (a.instance != b.instance) return false;
  const core::Vec3 ab = b.p_W - a.p_W;
  return std::abs(a.n_W.dot(ab)) <= kPlaneTol_m + kPlaneTolRel * a.r &&
         std::abs(b.n_W.dot(ab)) <= kPlaneTol_m + kPlaneTolRel * b.r;
}

// Incidence angle from its cosine, rad.
inline double Incidence(double cos_theta) { return std::acos(std::clamp(cos_theta, 0.0, 1.0)); }

// Noise dimensions of the keys.
enum NoiseDim : uint64_t { kDisparity = 0, kLateral = 1 };

// The key of a pixel's random numbers in one frame (core::NormalPairAt).
inline uint64_t NoiseKey(const Exposure& exposure, core::Stream stream, uint64_t pixel,
                         uint64_t dim) {
  const uint64_t frame = static_cast<uint64_t>(exposure.frame_index);
  return core::HashKey(
      {exposure.seed, static_cast<uint64_t>(stream), frame, exposure.sensor_id, pixel, 0, dim});
}

}  // namespace tofir::sensors::structured_light
