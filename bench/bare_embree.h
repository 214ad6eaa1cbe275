// The bare baseline every ray benchmark compares against: rtcIntersect1 on a RayScene's own
// Embree scene, one ray after another, in chunks of 1024 rays over `threads` threads (as the
// renderers split their work). Returns a checksum of the hit distances so nothing is optimised
// away.
#pragma once

#include <embree3/rtcore.h>

#include <algorithm>
#include <vector>

#include "core/threading.h"
#include "scenes/world/ray_scene.h"

namespace tofir::bench {

inline double BareEmbree(const scenes::RayScene& scene, const std::vector<scenes::Ray>& rays,
                         int threads) {
  constexpr std::size_t kChunk = 1024;
  const RTCScene rtc = scene.embree_scene();
  std::vector<double> sums((rays.size() + kChunk - 1) / kChunk, 0.0);
  core::ParallelFor(static_cast<int64_t>(sums.size()), 1, threads, [&](int64_t b, int64_t e) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    for (int64_t chunk = b; chunk < e; ++chunk) {
      double sum = 0;
      const std::size_t end = std::min(rays.size(), static_cast<std::size_t>(chunk + 1) * kChunk);
      for (std::size_t i = static_cast<std::size_t>(chunk) * kChunk; i < end; ++i) {
        RTCRayHit rh;
        scenes::ToEmbreeRay(rays[i], &rh);
        rtcIntersect1(rtc, &context, &rh);
        if (rh.hit.geomID != RTC_INVALID_GEOMETRY_ID) sum += rh.ray.tfar;
      }
      sums[chunk] = sum;
    }
  });
  double total = 0;
  for (double s : sums) total += s;
  return total;
}

}  // namespace tofir::bench
