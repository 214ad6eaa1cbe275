#include "sensor_models/structured_light/structured_light_shadow.h"

#include <algorithm>
#include <atomic>
#include <cstddef>

#include "core/threading.h"
#include "sensor_models/structured_light/structured_light_film.h"

namespace tofir::sensors::structured_light {

scenes::Ray ShadowRay(const Sample& s, const core::Vec3& projector_W) {
  const double eps = 1e-4 * std::max(1.0, s.r);
  const core::Vec3 origin = s.p_W + eps * s.n_W;
  scenes::Ray ray;
  ray.origin_W = origin.cast<float>();
  ray.direction_W = (projector_W - origin).normalized().cast<float>();
  ray.t_near = 0;
  ray.t_far = static_cast<float>((projector_W - origin).norm());
  ray.time = 0;
  return ray;
}

int64_t TraceProjectorShadows(const FrameRays& rays, const std::vector<Sample>& chosen, int W,
                              int H, std::vector<uint8_t>* reason,
                              core::StructuredLightFrame* out) {
  std::atomic<int64_t> n_shadow{0};
  core::ParallelFor(H, 4, rays.threads(), [&](int64_t b, int64_t e) {
    scenes::Ray packet[kPacket];
    bool blocked[kPacket];
    std::size_t index[kPacket];
    int count = 0;
    auto flush = [&] {
      rays.Occluded16(packet, count, blocked);
      for (int k = 0; k < count; ++k) {
        if (!blocked[k]) continue;
        (*reason)[index[k]] = static_cast<uint8_t>(DepthInvalid::kShadow);
        WritePixel(PixelDepth{DepthInvalid::kShadow}, index[k], out);
      }
      n_shadow += count;
      count = 0;
    };
    for (int64_t v = b; v < e; ++v) {
      for (int u = 0; u < W; ++u) {
        const std::size_t p = static_cast<std::size_t>(v) * W + u;
        if ((*reason)[p] != static_cast<uint8_t>(DepthInvalid::kValid)) continue;
        packet[count] = ShadowRay(chosen[p], rays.projector_W());
        index[count++] = p;
        if (count == kPacket) flush();
      }
      if (count > 0) flush();
    }
  });
  return n_shadow;
}

}  // namespace tofir::sensors::structured_light
