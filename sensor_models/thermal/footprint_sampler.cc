#include "sensor_models/thermal/footprint_sampler.h"

#include <algorithm>
#include <cmath>

#include "core/threading.h"

namespace tofir::sensors::thermal {

using core::Vec3;

namespace {

// All corners on one triangle of a curved mirror: a stratum that lands on that triangle takes
// its hit from the triangle without a BVH query (the reference's hit up to rounding; the
// no-feature assumption of every corner rule), then traces its mirror ray as usual. The
// triangle's hit record in *triangle when so.
bool OnOneCurvedMirrorTriangle(const Response& S, const Corner* const* corners,
                               scenes::RayHit* triangle) {
  bool on_triangle = corners != nullptr;
  for (int q = 0; on_triangle && q < 4; ++q) {
    const Corner& k = *corners[q];
    on_triangle = k.hit && k.Curved() && S.IsMirror(k.material) &&
                  k.static_index == corners[0]->static_index && k.actor == corners[0]->actor &&
                  k.part == corners[0]->part && k.primitive == corners[0]->primitive;
  }
  if (on_triangle) {
    triangle->distance_m = static_cast<float>(corners[0]->r);
    triangle->static_index = corners[0]->static_index;
    triangle->actor = corners[0]->actor;
    triangle->part = corners[0]->part;
    triangle->primitive = corners[0]->primitive;
  }
  return on_triangle;
}

}  // namespace

void TraceCorners(const Response& S, const std::vector<Vec3>& corner_dir_C, int corners_w,
                  int corners_h, int threads, NoiseCachePool* caches,
                  std::vector<Corner>* corners) {
  const int CW = corners_w, CH = corners_h;
  corners->resize(static_cast<std::size_t>(CW) * CH);
  const int tiles_x = (CW + 3) / 4, tiles_y = (CH + 3) / 4;
  core::ParallelFor(static_cast<int64_t>(tiles_x) * tiles_y, 8, threads, [&](int64_t b, int64_t e) {
    const NoiseCachePool::Lease cache(caches);
    scenes::Ray rays[kPacket];
    scenes::RayHit hits[kPacket];
    int index[kPacket];
    for (int64_t t = b; t < e; ++t) {
      const int tx = static_cast<int>(t % tiles_x), ty = static_cast<int>(t / tiles_x);
      int count = 0;
      for (int j = ty * 4; j < std::min(CH, ty * 4 + 4); ++j) {
        for (int i = tx * 4; i < std::min(CW, tx * 4 + 4); ++i) {
          index[count] = j * CW + i;
          rays[count++] = S.MakeRay(corner_dir_C[j * CW + i]);
        }
      }
      S.scene.Intersect16(rays, count, hits);
      S.Log(rays, count);
      for (int k = 0; k < count; ++k) {
        (*corners)[index[k]] = S.ShadeCorner(rays[k], hits[k], cache.get());
      }
      S.primary += count;
    }
  });
}

FootprintSampler::FootprintSampler(const Response& S, const PixelClassifier& classifier,
                                   const StratumJitter& jitter,
                                   const std::vector<Vec3>& centre_dir_C, int margin)
    : S_(S),
      classifier_(classifier),
      jitter_(jitter),
      centre_dir_C_(centre_dir_C),
      margin_(margin),
      padded_w_(S.P.intrinsics.width + 2 * margin),
      spp_(S.P.samples_per_pixel),
      n_strata_(static_cast<int>(std::lround(std::sqrt(S.P.samples_per_pixel)))) {}

void FootprintSampler::SampleAll(int threads, NoiseCachePool* caches,
                                 std::vector<double>* radiance) const {
  core::ParallelFor(static_cast<int64_t>(radiance->size()), 64, threads, [&](int64_t b, int64_t e) {
    const NoiseCachePool::Lease cache(caches);
    for (int64_t p = b; p < e; ++p) {
      (*radiance)[p] = Footprint(static_cast<int>(p), nullptr, cache.get());
    }
  });
}

void FootprintSampler::SampleAdaptive(const std::vector<Corner>& corners, int threads,
                                      NoiseCachePool* caches, std::vector<double>* radiance) const {
  const int Wp = padded_w_, CW = Wp + 1;
  core::ParallelFor(static_cast<int64_t>(radiance->size()), 64, threads, [&](int64_t b, int64_t e) {
    const NoiseCachePool::Lease cache(caches);
    for (int64_t p = b; p < e; ++p) {
      const int i = static_cast<int>(p % Wp), j = static_cast<int>(p / Wp);
      const Corner* c[4] = {&corners[j * CW + i], &corners[j * CW + i + 1],
                            &corners[(j + 1) * CW + i], &corners[(j + 1) * CW + i + 1]};
      (*radiance)[p] = AdaptivePixel(static_cast<int>(p), c, cache.get());
    }
  });
}

double FootprintSampler::AdaptivePixel(int p, const Corner* const c[4],
                                       TemperatureNoiseCache* cache) const {
  switch (classifier_.Classify(c, cache)) {
    case PixelKind::kSmooth:
      return 0.25 * (c[0]->radiance + c[1]->radiance + c[2]->radiance + c[3]->radiance);
    case PixelKind::kTexture:
      ++S_.textured;
      return TexturePatch(p, c, 0, 0, 1, cache);
    case PixelKind::kRefine:
      ++S_.refined;
      return Refine(p, c, cache);
    case PixelKind::kEdge:
      break;
  }
  ++S_.edges;
  return Footprint(p, c, cache);
}

void FootprintSampler::TracePacket(const scenes::Ray* rays, int count, const Corner* const* corners,
                                   TemperatureNoiseCache* cache, scenes::RayHit* hits,
                                   double* sum) const {
  const Response& S = S_;
  S.scene.Intersect16(rays, count, hits);
  S.Log(rays, count);
  for (int k = 0; k < count; ++k) {
    double estimate = 0;
    const bool shared = corners != nullptr && hits[k].Hit() && S.IsMirror(hits[k].material) &&
                        classifier_.MirrorEstimate(rays[k], hits[k], corners, &estimate);
    *sum += S.Radiance(rays[k], hits[k], 0, cache, nullptr, shared ? &estimate : nullptr);
  }
}

double FootprintSampler::Footprint(int p, const Corner* const* corners,
                                   TemperatureNoiseCache* cache, double x0, double y0,
                                   double w) const {
  const Response& S = S_;
  const int m = margin_, i = p % padded_w_, j = p / padded_w_;
  scenes::Ray rays[kPacket];
  scenes::RayHit hits[kPacket];
  double sum = 0;
  int count = 0, traced = 0, samples = 0;
  scenes::RayHit triangle;
  const bool on_triangle = OnOneCurvedMirrorTriangle(S, corners, &triangle);
  for (int s = 0; s < spp_; ++s) {
    Vec3 dir = centre_dir_C_[p];
    if (spp_ > 1) {
      const int sx = s % n_strata_, sy = s / n_strata_;
      double ux = 0, uy = 0;
      jitter_.At(p, s, &ux, &uy);
      const double x = (sx + ux) / n_strata_, y = (sy + uy) / n_strata_;
      if (x < x0 || x >= x0 + w || y < y0 || y >= y0 + w) continue;
      dir = S.P.intrinsics.RayDirection(core::Vec2(i - m - 0.5 + x, j - m - 0.5 + y));
    }
    rays[count] = S.MakeRay(dir);
    scenes::RayHit direct;
    if (on_triangle && S.scene.IntersectSameTriangle(triangle, rays[count], &direct)) {
      sum += S.Radiance(rays[count], direct, 0, cache);
      ++samples;
      continue;
    }
    if (++count == kPacket) {
      TracePacket(rays, count, corners, cache, hits, &sum);
      traced += count;
      samples += count;
      count = 0;
    }
  }
  if (count > 0) {
    TracePacket(rays, count, corners, cache, hits, &sum);
    traced += count;
    samples += count;
  }
  S.primary += traced;
  return sum / samples;
}

double FootprintSampler::TexturePatch(int p, const Corner* const* c, double x0, double y0, double w,
                                      TemperatureNoiseCache* cache) const {
  double sum = 0;
  int n = 0;
  for (int s = 0; s < spp_; ++s) {
    const int sx = s % n_strata_, sy = s / n_strata_;
    double ux = 0, uy = 0;
    jitter_.At(p, s, &ux, &uy);
    const double x = ((sx + ux) / n_strata_ - x0) / w;
    const double y = ((sy + uy) / n_strata_ - y0) / w;
    if (x < 0 || x >= 1 || y < 0 || y >= 1) continue;
    const Vec3 p_W =
        (1 - y) * ((1 - x) * c[0]->p_W + x * c[1]->p_W) + y * ((1 - x) * c[2]->p_W + x * c[3]->p_W);
    sum += S_.SurfaceRadiance(p_W, c[0]->material, c[0]->actor, c[0]->part, cache);
    ++n;
  }
  // (Every quarter of a pixel holds at least one of n x n >= 2 x 2 strata.)
  return sum / n;
}

double FootprintSampler::Refine(int p, const Corner* const c[4],
                                TemperatureNoiseCache* cache) const {
  const Response& S = S_;
  const int m = margin_, i = p % padded_w_, j = p / padded_w_;
  // top, left, centre, right, bottom, in pixel units from the corner c[0]
  const double at[5][2] = {{0.5, 0}, {0, 0.5}, {0.5, 0.5}, {1, 0.5}, {0.5, 1}};
  scenes::Ray rays[5];
  scenes::RayHit hits[5];
  for (int k = 0; k < 5; ++k) {
    rays[k] = S.MakeRay(
        S.P.intrinsics.RayDirection(core::Vec2(i - m - 0.5 + at[k][0], j - m - 0.5 + at[k][1])));
  }
  S.scene.Intersect16(rays, 5, hits);
  S.Log(rays, 5);
  S.primary += 5;
  Corner mid[5];
  for (int k = 0; k < 5; ++k) mid[k] = S.ShadeCorner(rays[k], hits[k], cache);
  const Corner* squares[4][4] = {{c[0], &mid[0], &mid[1], &mid[2]},
                                 {&mid[0], c[1], &mid[2], &mid[3]},
                                 {&mid[1], &mid[2], c[2], &mid[4]},
                                 {&mid[2], &mid[3], &mid[4], c[3]}};
  double sum = 0;
  for (int q = 0; q < 4; ++q) {
    const Corner* const* sq = squares[q];
    const PixelKind kind = classifier_.Classify(sq, cache);
    if (kind == PixelKind::kSmooth) {
      sum += 0.25 * (sq[0]->radiance + sq[1]->radiance + sq[2]->radiance + sq[3]->radiance);
    } else if (kind == PixelKind::kTexture) {
      sum += TexturePatch(p, sq, 0.5 * (q % 2), 0.5 * (q / 2), 0.5, cache);
    } else {
      sum += Footprint(p, sq, cache, 0.5 * (q % 2), 0.5 * (q / 2), 0.5);
    }
  }
  return 0.25 * sum;
}

}  // namespace tofir::sensors::thermal
