#include "sensor_models/thermal/thermal_response.h"

#include <algorithm>

namespace tofir::sensors::thermal {

using core::Vec3;

Response::Response(const ThermalParameters& P_, const ParticipatingMedium& medium_,
                   const PlanckTable& planck_, const scenes::World& world_,
                   const scenes::RayScene& scene_, const scenes::WorldPose& pose,
                   const core::Transform& X_WC_)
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

void Response::Log(const scenes::Ray* rays, int count) const {
  if (ray_log == nullptr) return;
  const std::lock_guard<std::mutex> lock(log_mutex);
  ray_log->insert(ray_log->end(), rays, rays + count);
}

scenes::Ray Response::MakeRay(const Vec3& dir_C) const {
  scenes::Ray r;
  r.origin_W = X_WC.translation().cast<float>();
  r.direction_W = (X_WC.linear() * dir_C).normalized().cast<float>();
  r.t_near = 0;
  r.t_far = static_cast<float>(P.max_range_m);
  return r;
}

double Response::Radiance(const scenes::Ray& ray, const scenes::RayHit& h, int depth,
                          TemperatureNoiseCache* cache, Detail* detail,
                          const double* mirror_estimate) const {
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
      const double L_mirror = mirror_estimate != nullptr
                                  ? *mirror_estimate
                                  : MirrorRadiance(ray, h, p_W, end, depth, cache, detail);
      reflected = s * L_mirror + (1 - s) * L_air;
    }
    surface = eps * planck.Radiance(temps.At_K(h.material, p_obj, cache)) + (1 - eps) * reflected;
  }
  return tau * surface + (1 - tau) * L_air;
}

double Response::MirrorRadiance(const scenes::Ray& ray, const scenes::RayHit& h, const Vec3& p_W,
                                double end, int depth, TemperatureNoiseCache* cache,
                                Detail* detail) const {
  const Vec3 d = ray.direction_W.cast<double>();
  // The mirror direction about the shading normal (whose sign does not matter), or about the
  // geometric one where that would leave below the surface (incidence more grazing than the
  // shading normal's tilt); n turned to the side the ray came from (inside a tube too) for that
  // test and the origin's offset.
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
  const double L_mirror = Radiance(m, hm, depth + 1, cache);
  if (detail != nullptr) {
    detail->mirror = MirrorId(hm);
    detail->mirror_radiance = L_mirror;
  }
  return L_mirror;
}

Corner Response::ShadeCorner(const scenes::Ray& ray, const scenes::RayHit& h,
                             TemperatureNoiseCache* cache) const {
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
  c.radiance = Radiance(ray, h, 0, cache, &detail);
  c.tau = detail.tau;
  c.mirror = detail.mirror;
  c.mirror_radiance = detail.mirror_radiance;
  return c;
}

double Response::SurfaceRadiance(const Vec3& p_W, int material, int actor, int part,
                                 TemperatureNoiseCache* cache) const {
  const Vec3 o = X_WC.translation();
  const Vec3 v = p_W - o;
  const double r = v.norm();
  const double tau = medium.empty() ? 1.0 : medium.Transmittance(o, v / r, 0.0, r, Band::kLwir);
  const Vec3 p_obj = actor >= 0 ? Vec3(X_PW[actor][part] * p_W) : p_W;
  const double eps = emissivity[material];
  const double surface =
      eps * planck.Radiance(temps.At_K(material, p_obj, cache)) + (1 - eps) * L_air;
  return tau * surface + (1 - tau) * L_air;
}

}  // namespace tofir::sensors::thermal
