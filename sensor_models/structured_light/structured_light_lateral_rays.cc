#include "sensor_models/structured_light/structured_light_lateral_rays.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>

#include "core/threading.h"

namespace tofir::sensors::structured_light {
namespace {

// The shifted rays of one thread's rows, traced a packet at a time: consecutive chosen pixels
// of a row, shifted by at most R px, make a coherent packet. Rays that find nothing before the
// depth bound and whose centre can be valid are collected for a second packet to max_range_m.
class LateralPackets {
 public:
  LateralPackets(const FrameRays& rays, const std::vector<uint8_t>& possible, float max_range,
                 std::vector<Sample>* centre)
      : rays_(rays), possible_(possible), max_range_(max_range), centre_(*centre) {}

  void Add(std::size_t p, const scenes::Ray& ray) {
    index_[count_] = p;
    packet_[count_] = ray;
    if (++count_ == kPacket) Flush();
  }
  // Traces what a row left in the packets.
  void EndRow() {
    if (count_ > 0) Flush();
    if (n_full_ > 0) FlushFull();
  }
  int64_t traced() const { return traced_; }

 private:
  void Flush() {
    rays_.Intersect16(packet_, count_, hits_);
    for (int k = 0; k < count_; ++k) {
      const Sample s = MakeSample(packet_[k], hits_[k]);
      Sample& c = centre_[index_[k]];
      if (!s.hit && packet_[k].t_far < max_range_) {
        // Nothing before the depth bound: only a centre that can be valid needs the rest.
        if (possible_[index_[k]]) {
          full_[n_full_] = packet_[k];
          full_[n_full_].t_far = max_range_;
          full_index_[n_full_++] = index_[k];
          if (n_full_ == kPacket) FlushFull();
        }
        continue;
      }
      if (!SameSurface(c, s)) c = s;
    }
    traced_ += count_;
    count_ = 0;
  }
  void FlushFull() {
    rays_.Intersect16(full_, n_full_, full_hits_);
    for (int k = 0; k < n_full_; ++k) {
      const Sample s = MakeSample(full_[k], full_hits_[k]);
      if (!SameSurface(centre_[full_index_[k]], s)) centre_[full_index_[k]] = s;
    }
    traced_ += n_full_;
    n_full_ = 0;
  }

  const FrameRays& rays_;
  const std::vector<uint8_t>& possible_;
  const float max_range_;
  std::vector<Sample>& centre_;
  scenes::Ray packet_[kPacket], full_[kPacket];
  scenes::RayHit hits_[kPacket], full_hits_[kPacket];
  std::size_t index_[kPacket], full_index_[kPacket];
  int count_ = 0, n_full_ = 0;
  int64_t traced_ = 0;
};

}  // namespace

void LateralShift_px(const Exposure& exposure, uint64_t pixel, double sigma_px, int R, double* du,
                     double* dv) {
  core::NormalPairAt(NoiseKey(exposure, core::Stream::kPixelSamples, pixel, kLateral), du, dv);
  *du *= sigma_px;
  *dv *= sigma_px;
  const double len = std::hypot(*du, *dv);
  if (len > R) {
    *du *= R / len;
    *dv *= R / len;
  }
}

int64_t TraceLateralSamples(const StructuredLightCamera& camera, const FrameRays& rays,
                            const Exposure& exposure, const LateralPixels& pixels,
                            std::vector<Sample>* centre) {
  const StructuredLightParameters& P = camera.params();
  const int W = P.intrinsics.width, H = P.intrinsics.height;
  const int R = camera.lateral_radius_px();
  const double z_bound = camera.valid_depth_bound_m();
  std::atomic<int64_t> n_lateral{0};
  core::ParallelFor(H, 4, rays.threads(), [&](int64_t b, int64_t e) {
    LateralPackets packets(rays, pixels.possible, static_cast<float>(P.max_range_m), centre);
    for (int64_t v = b; v < e; ++v) {
      for (int u = 0; u < W; ++u) {
        const std::size_t p = static_cast<std::size_t>(v) * W + u;
        if (!pixels.shifted[p]) continue;
        const Sample& c = (*centre)[p];
        double du, dv;
        LateralShift_px(exposure, p, camera.LateralNoise_px(c.hit ? Incidence(c.cos_c) : 0.0), R,
                        &du, &dv);
        const core::Vec3 dir_C = P.intrinsics.RayDirection(core::Vec2(u + du, v + dv));
        scenes::Ray ray = rays.Make(dir_C);
        ray.t_far = static_cast<float>(std::min(P.max_range_m, z_bound / dir_C.z()));
        packets.Add(p, ray);
      }
      packets.EndRow();
    }
    n_lateral += packets.traced();
  });
  return n_lateral;
}

}  // namespace tofir::sensors::structured_light
