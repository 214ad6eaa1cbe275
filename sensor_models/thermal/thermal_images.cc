// The PNG images of a thermal frame (thermal_camera.h): centi-Kelvin, counts and the preview.
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "sensor_models/thermal/thermal_camera.h"

namespace tofir::sensors {

core::ImageU16 ThermalCentiKelvin(const core::ThermalFrame& frame) {
  core::ImageU16 ck(frame.width(), frame.height());
  if (frame.mode != core::ThermalMode::kRadiometric || frame.temperature_K.empty()) return ck;
  for (std::size_t i = 0; i < ck.size(); ++i) {
    const double t = frame.temperature_K.data()[i];
    ck.data()[i] =
        std::isfinite(t) ? static_cast<uint16_t>(std::clamp(std::round(100 * t), 1.0, 65535.0)) : 0;
  }
  return ck;
}

core::ImageU8 ThermalPreview(const core::ThermalFrame& frame, double min_K, double max_K) {
  const int W = frame.width(), H = frame.height();
  TOFIR_CHECK(max_K > min_K);
  const bool radiometric =
      frame.mode == core::ThermalMode::kRadiometric && !frame.temperature_K.empty();
  cv::Mat grey(H, W, CV_8UC1), valid(H, W, CV_8UC1);
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      double s = 0;
      bool ok = true;
      if (radiometric) {
        const double t = frame.temperature_K.at(x, y);
        ok = std::isfinite(t);
        s = ok ? (t - min_K) / (max_K - min_K) : 0;
      } else {
        s = frame.counts.at(x, y) / static_cast<double>(frame.counts_max());
      }
      grey.at<uint8_t>(y, x) = static_cast<uint8_t>(std::lround(255 * std::clamp(s, 0.0, 1.0)));
      valid.at<uint8_t>(y, x) = ok ? 1 : 0;
    }
  }
  cv::Mat bgr;
  cv::applyColorMap(grey, bgr, cv::COLORMAP_INFERNO);
  core::ImageU8 rgb(W, H, 3);
  for (int y = 0; y < H; ++y) {
    for (int x = 0; x < W; ++x) {
      if (!valid.at<uint8_t>(y, x)) continue;
      const cv::Vec3b c = bgr.at<cv::Vec3b>(y, x);
      for (int k = 0; k < 3; ++k) rgb.at(x, y, k) = c[2 - k];
    }
  }
  return rgb;
}

ThermalPngImages ThermalFrameToPngImages(const core::ThermalFrame& frame, double preview_min_K,
                                         double preview_max_K) {
  ThermalPngImages png;
  png.centi_kelvin = ThermalCentiKelvin(frame);
  png.counts = frame.counts;
  png.preview = ThermalPreview(frame, preview_min_K, preview_max_K);
  return png;
}

}  // namespace tofir::sensors
