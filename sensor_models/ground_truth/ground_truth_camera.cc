#include "sensor_models/ground_truth/ground_truth_camera.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "core/error.h"
#include "core/threading.h"
#include "sensor_models/camera/ray_tables.h"

namespace tofir::sensors {

GroundTruthCamera::GroundTruthCamera(const core::CameraIntrinsics& intrinsics, double max_range_m)
    : intrinsics_(intrinsics), max_range_m_(max_range_m) {
  if (intrinsics.width <= 0 || intrinsics.height <= 0) {
    throw core::Error("ground-truth camera needs a positive image size");
  }
  if (!(max_range_m > 0)) throw core::Error("ground-truth camera needs max_range_m > 0");
  // Pixel centres through the distortion model, computed once: undistorting iterates.
  directions_C_ = PixelCentreDirections(intrinsics);
}

void GroundTruthCamera::MakeRays(const core::Transform& X_WC, float time,
                                 std::vector<scenes::Ray>* rays,
                                 std::vector<int>* pixel_index) const {
  const int W = intrinsics_.width, H = intrinsics_.height;
  rays->clear();
  rays->reserve(directions_C_.size());
  if (pixel_index != nullptr) {
    pixel_index->clear();
    pixel_index->reserve(directions_C_.size());
  }
  const core::Mat3 R_WC = X_WC.linear();
  const core::Vec3f origin = X_WC.translation().cast<float>();
  for (int ty = 0; ty < tiles_y(); ++ty) {
    for (int tx = 0; tx < tiles_x(); ++tx) {
      for (int v = ty * kTile; v < std::min(H, (ty + 1) * kTile); ++v) {
        for (int u = tx * kTile; u < std::min(W, (tx + 1) * kTile); ++u) {
          const int p = v * W + u;
          scenes::Ray r;
          r.origin_W = origin;
          r.direction_W = (R_WC * directions_C_[p]).cast<float>();
          r.t_far = static_cast<float>(max_range_m_);
          r.time = time;
          rays->push_back(r);
          if (pixel_index != nullptr) pixel_index->push_back(p);
        }
      }
    }
  }
}

void GroundTruthCamera::Render(const scenes::RayScene& scene, const core::Transform& X_WC,
                               int threads, GroundTruthImages* out, float time) const {
  const int W = intrinsics_.width, H = intrinsics_.height;
  auto fit = [&](auto& image, int channels) {
    using ImageT = std::decay_t<decltype(image)>;
    if (image.width() != W || image.height() != H || image.channels() != channels) {
      image = ImageT(W, H, channels);
    }
  };
  fit(out->depth_m, 1);
  fit(out->distance_m, 1);
  fit(out->normal_C, 3);
  fit(out->instance, 1);
  fit(out->semantic_class, 1);

  const core::Mat3 R_WC = X_WC.linear();
  const Eigen::Matrix3f R_CW = R_WC.transpose().cast<float>();
  const core::Vec3f origin = X_WC.translation().cast<float>();
  const float t_far = static_cast<float>(max_range_m_);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const int tx_count = tiles_x();

  // One 4 x 4 tile per Embree packet; each tile's pixels are written by exactly one task.
  core::ParallelFor(
      static_cast<int64_t>(tx_count) * tiles_y(), 16, threads, [&](int64_t begin, int64_t end) {
        scenes::Ray rays[16];
        scenes::RayHit hits[16];
        int pixels[16];
        for (int64_t tile = begin; tile < end; ++tile) {
          const int tx = static_cast<int>(tile % tx_count), ty = static_cast<int>(tile / tx_count);
          int count = 0;
          for (int v = ty * kTile; v < std::min(H, (ty + 1) * kTile); ++v) {
            for (int u = tx * kTile; u < std::min(W, (tx + 1) * kTile); ++u) {
              const int p = v * W + u;
              scenes::Ray& r = rays[count];
              r.origin_W = origin;
              r.direction_W = (R_WC * directions_C_[p]).cast<float>();
              r.t_near = 0.0f;
              r.t_far = t_far;
              r.time = time;
              pixels[count++] = p;
            }
          }
          scene.Intersect16(rays, count, hits);
          for (int i = 0; i < count; ++i) {
            const int p = pixels[i];
            const int u = p % W, v = p / W;
            const scenes::RayHit& h = hits[i];
            if (!h.Hit()) {
              out->depth_m.at(u, v) = nan;
              out->distance_m.at(u, v) = nan;
              for (int c = 0; c < 3; ++c) out->normal_C.at(u, v, c) = 0.0f;
              out->instance.at(u, v) = scenes::kNoInstance;
              out->semantic_class.at(u, v) = static_cast<uint8_t>(scenes::SemanticClass::kNone);
              continue;
            }
            const core::Vec3& d_C = directions_C_[p];
            out->distance_m.at(u, v) = h.distance_m;
            out->depth_m.at(u, v) = static_cast<float>(h.distance_m * d_C.z());
            core::Vec3f n_C = R_CW * h.normal_W;
            if (n_C.dot(d_C.cast<float>()) > 0.0f) n_C = -n_C;
            for (int c = 0; c < 3; ++c) out->normal_C.at(u, v, c) = n_C[c];
            out->instance.at(u, v) = h.instance_id;
            out->semantic_class.at(u, v) = static_cast<uint8_t>(h.semantic_class);
          }
        }
      });
}

core::ImageU16 MetresToMillimetres(const core::ImageF& metres) {
  core::ImageU16 mm(metres.width(), metres.height(), metres.channels());
  for (std::size_t i = 0; i < metres.size(); ++i) {
    const double m = metres.data()[i];
    uint16_t value = 0;
    if (std::isfinite(m) && m > 0) {
      const double r = std::round(m * 1000.0);
      value = static_cast<uint16_t>(std::min(r, 65535.0));
    }
    mm.data()[i] = value;
  }
  return mm;
}

}  // namespace tofir::sensors
