// The lamps' unmodulated light on what each ToF pixel sees (docs/tof.md "Lamps", "Adaptive
// sampling rule" 6).
#include "sensor_models/tof/tof_frame_renderer.h"

#include <algorithm>
#include <cmath>

namespace tofir::sensors::internal {
namespace {

// Lamps adding less irradiance than this (0.2 % of the default uniform ambient) get no shadow ray.
constexpr double kLampCutoff_w_m2 = 1e-5;

// The surface a pixel sees, as the lamps light it.
struct LampSurface {
  bool hit = false;
  Vec3 x = Vec3::Zero(), n = Vec3::Zero(), o = Vec3::Zero(), d = Vec3::Zero();
  double r = 0, E = 0;          // E: lamp irradiance, W/m^2
  double per_irradiance_e = 0;  // offset electrons per W/m^2 of lamp irradiance
  double budget_e = 0;          // what is left of kNoiseFraction sigma_B
  int material = -1;
};

// Rays of one batch and their hits, work space of one LampAmbient call (set up once, not per lamp).
struct LampRays {
  scenes::Ray rays[kPacket];
  scenes::RayHit hits[kPacket];
};

// The surface of patch pixel p: the centroid of its corner hits and their mean normal, turned to
// the camera.
void PatchSurface(const FrameRenderer& R, int p, const std::vector<Corner>& corners,
                  LampSurface* s) {
  const int W = R.W, u = p % W, v = p / W;
  for (int c :
       {v * (W + 1) + u, v * (W + 1) + u + 1, (v + 1) * (W + 1) + u, (v + 1) * (W + 1) + u + 1}) {
    const Corner& k = corners[c];
    const Vec3 n = k.n_W.cast<double>();
    s->x += 0.25 * k.p_W;
    s->n += n.dot(k.d_W) > 0 ? -n : n;
    s->material = k.material;
  }
  s->hit = true;
  s->n.normalize();
  s->o = R.camera.begin().translation();
  s->r = (s->x - s->o).norm();
  s->d = (s->x - s->o) / s->r;
}

// The surfaces pixels p0 .. p0 + count - 1 see: patches from their corners, the others from their
// centre rays (traced in one batch).
void FindLampSurfaces(const FrameRenderer& R, int p0, int count, const std::vector<Corner>& corners,
                      const std::vector<uint8_t>& patch, LampRays* batch, LampSurface* surf) {
  scenes::Ray* rays = batch->rays;
  scenes::RayHit* hits = batch->hits;
  int traced[kPacket], n_traced = 0;
  for (int i = 0; i < count; ++i) {
    const int p = p0 + i;
    if (!patch[p]) {
      rays[n_traced] = R.MakeRay(R.centre_dir_C[p], 0.0f);
      traced[n_traced++] = i;
      continue;
    }
    PatchSurface(R, p, corners, &surf[i]);
  }
  if (n_traced == 0) return;
  R.Trace(rays, n_traced, hits);
  R.Log(rays, n_traced);
  R.lamp_count += n_traced;
  for (int t = 0; t < n_traced; ++t) {
    const scenes::RayHit& h = hits[t];
    if (!h.Hit()) continue;
    LampSurface& s = surf[traced[t]];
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

// Each surface's offset electrons per unit irradiance and its noise budget kNoiseFraction sigma_B
// (B from `light0`).
void SetLampBudgets(const FrameRenderer& R, int p0, int count, const std::vector<Light>& light0,
                    LampSurface* surf) {
  for (int i = 0; i < count; ++i) {
    LampSurface& s = surf[i];
    if (!s.hit) continue;
    const int p = p0 + i;
    const double t = R.medium.empty() ? 1.0 : R.medium.Transmittance(s.o, s.d, 0.0, s.r);
    s.per_irradiance_e = R.electrons[p] * 0.5 * R.reflectance[s.material] / core::kPi * t;
    const double B = R.electrons[p] * 0.5 * (light0[p].n + light0[p].amb);
    s.budget_e = kNoiseFraction * 0.5 * std::sqrt(B + R.P.read_noise_e * R.P.read_noise_e);
  }
}

// Adds one lamp's irradiance to the surfaces: half of it where that fits in the budget, else all
// of it where a shadow ray (one batch) reaches the lamp.
void AddLampIrradiance(const FrameRenderer& R, const scenes::NirLamp& lamp, int count,
                       LampRays* batch, LampSurface* surf) {
  scenes::Ray* rays = batch->rays;
  scenes::RayHit* hits = batch->hits;
  double e[kPacket], dist[kPacket];
  Vec3 to[kPacket];
  int lit[kPacket], n_shadow = 0;
  for (int i = 0; i < count; ++i) {
    const LampSurface& s = surf[i];
    if (!s.hit) continue;
    to[i] = lamp.position_m - s.x;
    dist[i] = to[i].norm();
    to[i] /= dist[i];
    const double cos_s = s.n.dot(to[i]);
    if (!(dist[i] > 1e-3 && cos_s > 0)) continue;
    e[i] = lamp.IntensityTowards(-to[i]) * cos_s / (dist[i] * dist[i]);
    if (e[i] < kLampCutoff_w_m2) continue;
    const double t_lamp = R.medium.empty() ? 1.0 : R.medium.Transmittance(s.x, to[i], 0.0, dist[i]);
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
  if (n_shadow == 0) return;
  R.Trace(rays, n_shadow, hits);
  R.Log(rays, n_shadow);
  R.lamp_count += n_shadow;
  for (int t = 0; t < n_shadow; ++t) {
    if (hits[t].Hit()) continue;
    surf[lit[t]].E += e[lit[t]];
  }
}

}  // namespace

void FrameRenderer::LampAmbient(int p0, int count, const std::vector<Corner>& corners,
                                const std::vector<uint8_t>& patch, const std::vector<Light>& light0,
                                const std::vector<scenes::NirLamp>& lamps, double* amb) const {
  LampSurface surf[kPacket];
  LampRays batch;
  // What each pixel sees, and how much lamp light its offset's noise hides.
  FindLampSurfaces(*this, p0, count, corners, patch, &batch, surf);
  SetLampBudgets(*this, p0, count, light0, surf);
  // The irradiance of each lamp.
  for (const scenes::NirLamp& lamp : lamps) AddLampIrradiance(*this, lamp, count, &batch, surf);
  // Reflected as in Shade: rho E / pi, attenuated on the way to the camera.
  for (int i = 0; i < count; ++i) {
    const LampSurface& s = surf[i];
    amb[i] = 0;
    if (s.E == 0) continue;
    const double t = medium.empty() ? 1.0 : medium.Transmittance(s.o, s.d, 0.0, s.r);
    amb[i] = reflectance[s.material] * s.E / core::kPi * t;
  }
}

}  // namespace tofir::sensors::internal
