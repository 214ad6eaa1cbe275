// The 16-bit PNG images of a ToF frame (docs/tof.md "Outputs").
#include <algorithm>
#include <cmath>

#include "sensor_models/ground_truth/ground_truth_camera.h"  // MetresToMillimetres
#include "sensor_models/tof/tof_camera.h"

namespace tofir::sensors {

ToFPngImages ToFFrameToPngImages(const core::ToFFrame& frame) {
  const int W = frame.width(), H = frame.height();
  ToFPngImages png;
  // The same millimetres as the ground truth's, so that the PLY's points (PointMask) are
  // exactly the non-zero pixels of depth_mm.
  png.distance_mm = MetresToMillimetres(frame.distance_m);
  png.depth_mm = MetresToMillimetres(frame.depth_m);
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

}  // namespace tofir::sensors
