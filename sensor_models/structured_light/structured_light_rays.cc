#include "sensor_models/structured_light/structured_light_rays.h"

#include <algorithm>

#include "core/threading.h"

namespace tofir::sensors::structured_light {

FrameRays::FrameRays(const scenes::RayScene* scene, const core::Transform& X_WC, double baseline_m,
                     double max_range_m, int threads, std::vector<scenes::Ray>* ray_log)
    : scene_(scene),
      X_WC_(X_WC),
      X_CW_(X_WC.inverse()),
      o_W_(X_WC.translation()),
      projector_W_(X_WC * core::Vec3(baseline_m, 0, 0)),
      max_range_m_(max_range_m),
      threads_(threads),
      ray_log_(ray_log) {}

void FrameRays::Intersect16(const scenes::Ray* rays, int count, scenes::RayHit* hits) const {
  scene_->Intersect16(rays, count, hits);
  Log(rays, count);
}

void FrameRays::Occluded16(const scenes::Ray* rays, int count, bool* blocked) const {
  scene_->Occluded16(rays, count, blocked);
  Log(rays, count);
}

void FrameRays::Log(const scenes::Ray* rays, int count) const {
  if (ray_log_ == nullptr) return;
  const std::lock_guard<std::mutex> lock(log_mutex_);
  ray_log_->insert(ray_log_->end(), rays, rays + count);
}

void TraceCentreSamples(const FrameRays& rays, const std::vector<core::Vec3>& centre_dir_C, int W,
                        int H, std::vector<Sample>* centre) {
  // The samples (34 MB at 640 x 480) stay allocated in the caller's workspace between frames:
  // fresh pages would cost a page fault each on every frame.
  centre->resize(static_cast<std::size_t>(W) * H);
  const int tiles_x = (W + kTile - 1) / kTile, tiles_y = (H + kTile - 1) / kTile;
  core::ParallelFor(static_cast<int64_t>(tiles_x) * tiles_y, 16, rays.threads(),
                    [&](int64_t b, int64_t e) {
                      scenes::Ray packet[kPacket];
                      scenes::RayHit hits[kPacket];
                      std::size_t index[kPacket];
                      for (int64_t t = b; t < e; ++t) {
                        const int tx = static_cast<int>(t % tiles_x);
                        const int ty = static_cast<int>(t / tiles_x);
                        int count = 0;
                        for (int v = ty * kTile; v < std::min(H, ty * kTile + kTile); ++v) {
                          for (int u = tx * kTile; u < std::min(W, tx * kTile + kTile); ++u) {
                            index[count] = static_cast<std::size_t>(v) * W + u;
                            packet[count] = rays.Make(centre_dir_C[index[count]]);
                            ++count;
                          }
                        }
                        rays.Intersect16(packet, count, hits);
                        for (int k = 0; k < count; ++k) {
                          (*centre)[index[k]] = MakeSample(packet[k], hits[k]);
                        }
                      }
                    });
}

}  // namespace tofir::sensors::structured_light
