// The ToF camera's response: the light of each bucket, multipath and the lamps.
#include "sensor_models/tof/tof_bucket_light.h"

#include <algorithm>

#include "core/threading.h"
#include "sensor_models/tof/tof_adaptive_sampler.h"

namespace tofir::sensors::internal {
namespace {

// Footprints of at most this many rays keep their directions and LED intensities for the frame's
// later buckets (n_pix x this x 32 bytes per workspace: 13 MB for the SR4000).
constexpr int kCachedFootprintRays = 16;

}  // namespace

void PrepareFrameBuffers(FrameRenderer* R, FrameBuffers* b) {
  const int n_pix = R->W * R->H, n_corners = (R->W + 1) * (R->H + 1);
  if (R->P.samples_per_pixel <= kCachedFootprintRays) {
    const std::size_t rays = static_cast<std::size_t>(n_pix) * R->P.samples_per_pixel;
    b->footprint_dir.resize(rays);
    b->footprint_led.resize(rays);
    b->footprint_ready.assign(n_pix, 0);
    R->footprint_dir = b->footprint_dir.data();
    R->footprint_led = b->footprint_led.data();
    R->footprint_ready = b->footprint_ready.data();
  }
  for (std::vector<Light>& l : b->light) l.resize(n_pix);  // every pixel written in every bucket
  b->corners0.resize(n_corners);
  b->corners.resize(n_corners);
  b->patch.assign(n_pix, 0);
  b->lamp_amb.assign(n_pix, 0);
}

void LightBucket(const scenes::World& world, const BucketPoses& bp, int k, scenes::RayScene* scene,
                 FrameRenderer* R, FrameBuffers* b) {
  const bool adaptive = R->P.sampling == ToFSampling::kAdaptive;
  PoseBucket(world, bp, k, R);
  // The pixels traced in this bucket; the others keep bucket 0's light (static).
  ListTracedPixels(k, adaptive, b->dynamic, b->light, &b->traced);
  if (b->traced.empty()) return;
  if (!adaptive || R->P.samples_per_pixel == 1) {
    SampleUniformly(*R, bp, k, scene, b);
  } else {
    SampleAdaptively(*R, bp, k, scene, b);
  }
  if (R->P.multipath) AddMultipath(*R, k, b);
  // Lamps: unmodulated light, the same in the four buckets (at bucket 0's pose).
  if (k == 0) ShadeLamps(*R, world, bp, b);
}

void SampleUniformly(const FrameRenderer& R, const BucketPoses& bp, int k, scenes::RayScene* scene,
                     FrameBuffers* b) {
  const std::vector<int>& traced = b->traced;
  std::vector<Light>& light = b->light[k];
  scene->SetPose(bp.world_b[k], &bp.world_e[k]);
  core::ParallelFor(static_cast<int64_t>(traced.size()), 64, R.threads,
                    [&](int64_t i0, int64_t i1) {
                      for (int64_t i = i0; i < i1; ++i)
                        light[traced[i]] = R.Footprint(traced[i], k);
                    });
  R.primary += static_cast<int64_t>(traced.size()) * R.P.samples_per_pixel;
}

void AddMultipath(const FrameRenderer& R, int k, FrameBuffers* b) {
  const std::vector<int>& traced = b->traced;
  std::vector<Light>& light = b->light[k];
  core::ParallelFor(static_cast<int64_t>(traced.size()), 64, R.threads,
                    [&](int64_t i0, int64_t i1) {
                      for (int64_t i = i0; i < i1; ++i)
                        light[traced[i]] += R.Multipath(traced[i], k);
                    });
}

void ShadeLamps(const FrameRenderer& R, const scenes::World& world, const BucketPoses& bp,
                FrameBuffers* b) {
  const std::vector<scenes::NirLamp> lamps = scenes::LampsAt(world, bp.world_b[0]);
  if (lamps.empty()) return;
  const int n_pix = R.W * R.H;
  core::ParallelFor((n_pix + kPacket - 1) / kPacket, 4, R.threads, [&](int64_t t0, int64_t t1) {
    for (int64_t t = t0; t < t1; ++t) {
      double amb[kPacket];
      const int p0 = static_cast<int>(t) * kPacket, count = std::min(kPacket, n_pix - p0);
      R.LampAmbient(p0, count, b->corners0, b->patch, b->light[0], lamps, amb);
      std::copy(amb, amb + count, b->lamp_amb.begin() + p0);
    }
  });
}

void AddLampAmbient(FrameBuffers* b) {
  const int n_pix = static_cast<int>(b->lamp_amb.size());
  for (int p = 0; p < n_pix; ++p) {
    for (int k = 0; k < 4; ++k) b->light[k][p].amb += b->lamp_amb[p];
  }
}

}  // namespace tofir::sensors::internal
