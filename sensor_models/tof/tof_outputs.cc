// The 16-bit PNG images and the PLY point cloud of a ToF frame (docs/tof.md "Outputs").
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "sensor_models/tof/tof_camera.h"

namespace tofir::sensors {

ToFPngImages ToFFrameToPngImages(const core::ToFFrame& frame) {
  const int W = frame.width(), H = frame.height();
  ToFPngImages png;
  auto to_mm = [&](const core::ImageF& m) {
    core::ImageU16 mm(W, H);
    for (std::size_t i = 0; i < m.size(); ++i) {
      const double x = m.data()[i];
      mm.data()[i] = std::isfinite(x) && x > 0
                         ? static_cast<uint16_t>(std::min(65535.0, std::round(x * 1000.0)))
                         : 0;
    }
    return mm;
  };
  png.distance_mm = to_mm(frame.distance_m);
  png.depth_mm = to_mm(frame.depth_m);
  png.amplitude = core::ImageU16(W, H);
  png.confidence = core::ImageU16(W, H);
  const double gain = frame.conversion_gain_e_per_dn;
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      if (!std::isfinite(frame.distance_m.at(u, v))) continue;
      png.amplitude.at(u, v) = static_cast<uint16_t>(
          std::clamp(std::round(frame.amplitude_e.at(u, v) / gain), 1.0, 65535.0));
      png.confidence.at(u, v) = static_cast<uint16_t>(
          std::clamp(std::round(frame.confidence.at(u, v) * 65535.0), 1.0, 65535.0));
    }
  }
  for (int k = 0; k < 4; ++k) {
    png.bucket[k] = core::ImageU16(W, H);
    for (std::size_t i = 0; i < frame.bucket_e[k].size(); ++i) {
      png.bucket[k].data()[i] = static_cast<uint16_t>(
          std::clamp(std::round(frame.bucket_e[k].data()[i] / gain), 0.0, 65535.0));
    }
  }
  return png;
}

void WritePointCloudPly(const core::ToFFrame& frame, std::ostream& out) {
  static_assert(sizeof(float) == 4 && std::numeric_limits<float>::is_iec559);
  const int W = frame.width(), H = frame.height();
  std::vector<float> body;  // x, y, z, amplitude per valid point, in the machine's byte order
  body.reserve(static_cast<std::size_t>(4) * W * H);
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      if (!std::isfinite(frame.distance_m.at(u, v))) continue;
      for (int c = 0; c < 3; ++c) body.push_back(frame.points_C.at(u, v, c));
      body.push_back(frame.amplitude_e.at(u, v));
    }
  }
  const uint16_t probe = 1;
  uint8_t first = 0;
  std::memcpy(&first, &probe, 1);
  if (first != 1) {  // big-endian machine: the file is little-endian
    for (float& f : body) {
      uint32_t b;
      std::memcpy(&b, &f, 4);
      b = (b >> 24) | ((b >> 8) & 0xff00u) | ((b << 8) & 0xff0000u) | (b << 24);
      std::memcpy(&f, &b, 4);
    }
  }
  out << "ply\nformat binary_little_endian 1.0\n"
      << "comment tofir ToF point cloud, camera frame (x right, y down, z forward), metres\n"
      << "element vertex " << body.size() / 4
      << "\nproperty float x\nproperty float y\nproperty float z\n"
      << "property float amplitude\nend_header\n";
  out.write(reinterpret_cast<const char*>(body.data()),
            static_cast<std::streamsize>(body.size() * sizeof(float)));
}

}  // namespace tofir::sensors
