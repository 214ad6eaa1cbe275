// The thermal camera's response (internal to sensor_models/thermal/): the in-band radiance a ray
// carries to the camera from what it hits, the physics of docs/thermal.md,
//   L = tau [eps L(T_s) + (1 - eps) (s L_mirror + (1 - s) L_air)] + (1 - tau) L_air,
// with the surface temperature T_s (surface_temperature.h), its emissivity eps and LWIR
// specularity s, the mirror radiance L_mirror traced up to kMaxBounces deep, and the medium's
// transmittance tau at air temperature. One Response per frame: materials, temperatures and the
// posed camera; shared by the threads of the frame (its ray counters are atomic).
#pragma once

#include <atomic>
#include <cstdint>
#include <mutex>
#include <vector>

#include "core/math.h"
#include "scenes/world/ray_scene.h"
#include "scenes/world/world.h"
#include "sensor_models/media/participating_medium.h"
#include "sensor_models/thermal/planck.h"
#include "sensor_models/thermal/surface_temperature.h"
#include "sensor_models/thermal/thermal_camera.h"

namespace tofir::sensors::thermal {

// Mirror reflections traced at most this deep; beyond, the surroundings at air temperature.
constexpr int kMaxBounces = 3;

// What the adaptive rule compares at a footprint corner (or any ray it shades), and its radiance.
struct Corner {
  bool hit = false;
  uint16_t instance = 0;
  int material = -1;
  int actor = -1, part = -1;
  int static_index = -1;
  uint32_t primitive = 0;  // the triangle hit
  int64_t mirror = -1;  // what the first mirror ray hit (see Response::MirrorId); -1: none traced
  core::Vec3 p_W = core::Vec3::Zero();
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
struct Response {
  Response(const ThermalParameters& P_, const ParticipatingMedium& medium_,
           const PlanckTable& planck_, const scenes::World& world_, const scenes::RayScene& scene_,
           const scenes::WorldPose& pose, const core::Transform& X_WC_);

  const ThermalParameters& P;
  const ParticipatingMedium& medium;
  const PlanckTable& planck;
  const scenes::RayScene& scene;
  SurfaceTemperatures temps;
  core::Transform X_WC;
  double L_air;  // surroundings and medium at air temperature, W m^-2 sr^-1
  std::vector<double> emissivity, specularity;  // [material]
  // [material]: eps variation_K max dL/dT, the radiance amplitude of the temperature texture
  std::vector<double> texture_amplitude;
  std::vector<std::vector<core::Transform>> X_PW;  // [actor][part]: world -> part frame
  mutable std::atomic<int64_t> primary{0}, mirror_rays{0}, edges{0}, textured{0}, refined{0};
  std::vector<scenes::Ray>* ray_log = nullptr;  // ThermalRenderStats::ray_log
  mutable std::mutex log_mutex;

  // Appends rays to ray_log (when set).
  void Log(const scenes::Ray* rays, int count) const;

  // The camera ray along dir_C (camera frame), out to max_range_m.
  scenes::Ray MakeRay(const core::Vec3& dir_C) const;

  // An id of what a mirror ray hit, for the adaptive rule: -2 nothing, else instance and material.
  static int64_t MirrorId(const scenes::RayHit& h) {
    return h.Hit() ? (static_cast<int64_t>(h.instance_id) << 32) | h.material : -2;
  }

  // Whether the radiance of `material` depends on the normal (it reflects a mirror image).
  bool IsMirror(int material) const {
    return specularity[material] > 0 && emissivity[material] < 1;
  }

  // The radiance arriving along `ray` from its hit `h` (docs/references.md):
  //   tau [eps L(T_s) + (1 - eps) (s L_mirror + (1 - s) L_air)] + (1 - tau) L_air.
  // With `mirror_estimate`, a mirror-like hit takes that L_mirror instead of tracing its mirror
  // ray. `detail` (when not null) receives tau and, when traced, the first mirror ray's MirrorId
  // and L_mirror (mirror -1 when none is traced). `cache`: the caller's noise scratch.
  struct Detail {
    double tau = 1;
    int64_t mirror = -1;
    double mirror_radiance = 0;
  };
  double Radiance(const scenes::Ray& ray, const scenes::RayHit& h, int depth,
                  TemperatureNoiseCache* cache, Detail* detail = nullptr,
                  const double* mirror_estimate = nullptr) const;

  // What the adaptive rule needs of a footprint corner's ray and hit.
  Corner ShadeCorner(const scenes::Ray& ray, const scenes::RayHit& h,
                     TemperatureNoiseCache* cache) const;

  // What Radiance gives for a ray from the camera centre hitting point p_W of a surface that is
  // not mirror-like (its radiance does not depend on the normal), without tracing it.
  double SurfaceRadiance(const core::Vec3& p_W, int material, int actor, int part,
                         TemperatureNoiseCache* cache) const;

 private:
  // L_mirror at hit point p_W of `ray` (hit `h`, `end` its distance): the radiance along the
  // mirror direction, traced one bounce deeper.
  double MirrorRadiance(const scenes::Ray& ray, const scenes::RayHit& h, const core::Vec3& p_W,
                        double end, int depth, TemperatureNoiseCache* cache, Detail* detail) const;
};

}  // namespace tofir::sensors::thermal
