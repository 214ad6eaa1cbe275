// The camera of one structured-light frame: camera and projector posed in the world, the rays
// through camera-frame directions, and tracing in Embree packets (every ray traced goes to the
// optional ray log). TraceCentreSamples traces the pixel-centre rays.
#pragma once

#include <cstddef>
#include <mutex>
#include <vector>

#include "core/math.h"
#include "scenes/world/ray_scene.h"
#include "sensor_models/structured_light/structured_light_sample.h"

namespace tofir::sensors::structured_light {

// Rays per Embree packet; pixel-centre rays go in 4 x 4 tiles.
constexpr int kPacket = 16;
constexpr int kTile = 4;

class FrameRays {
 public:
  // `scene` posed for the frame; `ray_log` (may be null) receives a copy of every ray traced.
  FrameRays(const scenes::RayScene* scene, const core::Transform& X_WC, double baseline_m,
            double max_range_m, int threads, std::vector<scenes::Ray>* ray_log);

  const core::Transform& X_WC() const { return X_WC_; }
  const core::Transform& X_CW() const { return X_CW_; }
  const core::Vec3& o_W() const { return o_W_; }                  // camera centre
  const core::Vec3& projector_W() const { return projector_W_; }  // +b along the camera x axis
  int threads() const { return threads_; }

  // The ray from the camera centre along dir_C (camera frame), out to max_range_m.
  scenes::Ray Make(const core::Vec3& dir_C) const {
    scenes::Ray r;
    r.origin_W = o_W_.cast<float>();
    r.direction_W = (X_WC_.linear() * dir_C).normalized().cast<float>();
    r.t_near = 0;
    r.t_far = static_cast<float>(max_range_m_);
    r.time = 0;
    return r;
  }
  // Nearest hits and occlusion of up to kPacket rays as one packet.
  void Intersect16(const scenes::Ray* rays, int count, scenes::RayHit* hits) const;
  void Occluded16(const scenes::Ray* rays, int count, bool* blocked) const;

 private:
  void Log(const scenes::Ray* rays, int count) const;

  const scenes::RayScene* scene_;
  const core::Transform X_WC_, X_CW_;
  const core::Vec3 o_W_, projector_W_;
  const double max_range_m_;
  const int threads_;
  std::vector<scenes::Ray>* const ray_log_;
  mutable std::mutex log_mutex_;
};

// Pixel-centre rays in 4 x 4 tiles (one packet each) along centre_dir_C (W x H, camera frame);
// every sample of `centre` (resized to W x H) written.
void TraceCentreSamples(const FrameRays& rays, const std::vector<core::Vec3>& centre_dir_C, int W,
                        int H, std::vector<Sample>* centre);

}  // namespace tofir::sensors::structured_light
