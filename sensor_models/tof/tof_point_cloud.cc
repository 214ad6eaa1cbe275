#include "sensor_models/tof/tof_point_cloud.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "core/error.h"
#include "sensor_models/ground_truth/ground_truth_camera.h"  // MetresToMillimetres

namespace tofir::sensors {
namespace {

// Appends `value` in little-endian byte order.
template <typename T>
void PutLittleEndian(T value, std::vector<char>* body) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  const uint16_t probe = 1;
  uint8_t first = 0;
  std::memcpy(&first, &probe, 1);
  if (first != 1) {  // big-endian machine: the file is little-endian
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
  }
  body->insert(body->end(), bytes, bytes + sizeof(T));
}

}  // namespace

core::ImageU8 PointMask(const core::ToFFrame& frame) {
  const core::ImageU16 depth_mm = MetresToMillimetres(frame.depth_m);
  core::ImageU8 mask(frame.width(), frame.height());
  for (std::size_t i = 0; i < depth_mm.size(); ++i) {
    mask.data()[i] = depth_mm.data()[i] > 0 && std::isfinite(frame.distance_m.data()[i]) ? 1 : 0;
  }
  return mask;
}

bool TrulyWrapped(const core::ToFFrame& frame, float true_distance_m) {
  return std::isfinite(true_distance_m) && true_distance_m > frame.unambiguous_range_m;
}

PhaseWrapping CountPhaseWrapping(const core::ToFFrame& frame, const core::ImageF& true_distance_m) {
  TOFIR_CHECK(true_distance_m.width() == frame.width() &&
              true_distance_m.height() == frame.height());
  const core::ImageU8 mask = PointMask(frame);
  PhaseWrapping w;
  for (std::size_t i = 0; i < mask.size(); ++i) {
    if (!mask.data()[i]) continue;
    ++w.points;
    if (TrulyWrapped(frame, true_distance_m.data()[i])) ++w.wrapped;
  }
  return w;
}

void WritePointCloudPly(const core::ToFFrame& frame, const core::ImageF& true_distance_m,
                        std::ostream& out) {
  static_assert(sizeof(float) == 4 && std::numeric_limits<float>::is_iec559);
  TOFIR_CHECK(true_distance_m.width() == frame.width() &&
              true_distance_m.height() == frame.height());
  const int W = frame.width(), H = frame.height();
  const core::ImageU8 mask = PointMask(frame);
  constexpr int kPointBytes = 5 * 4 + 1;
  std::vector<char> body;
  body.reserve(static_cast<std::size_t>(kPointBytes) * W * H);
  int points = 0;
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      if (!mask.at(u, v)) continue;
      ++points;
      for (int c = 0; c < 3; ++c) PutLittleEndian(frame.points_C.at(u, v, c), &body);
      PutLittleEndian(frame.amplitude_e.at(u, v), &body);
      PutLittleEndian(frame.confidence.at(u, v), &body);
      PutLittleEndian(static_cast<uint8_t>(TrulyWrapped(frame, true_distance_m.at(u, v))), &body);
    }
  }
  out << "ply\nformat binary_little_endian 1.0\n"
      << "comment tofir ToF point cloud, camera frame (x right, y down, z forward), metres\n"
      << "comment amplitude: demodulated amplitude A in electrons (e-)\n"
      << "comment confidence: from the phase SNR, in [0, 1]\n"
      << "comment wrapped: 1 where the true distance exceeds the unambiguous range "
      << frame.unambiguous_range_m << " m\n"
      << "element vertex " << points << "\nproperty float x\nproperty float y\nproperty float z\n"
      << "property float amplitude\nproperty float confidence\nproperty uchar wrapped\n"
      << "end_header\n";
  out.write(body.data(), static_cast<std::streamsize>(body.size()));
}

}  // namespace tofir::sensors
