#include "eval/report/previews.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "core/rng.h"
#include "scenes/world/world.h"

namespace tofir::eval {

core::ImageU8 ColorizeDepth(const core::ImageF& depth_m, double max_m) {
  const int w = depth_m.width(), h = depth_m.height();
  if (max_m <= 0) {
    std::vector<float> valid_depths;
    for (float d : depth_m.values()) {
      if (std::isfinite(d) && d > 0) valid_depths.push_back(d);
    }
    max_m = 1.0;
    if (!valid_depths.empty()) {
      auto p95 = valid_depths.begin() + (valid_depths.size() * 95) / 100;
      std::nth_element(valid_depths.begin(), p95, valid_depths.end());
      max_m = std::max(1.0, static_cast<double>(*p95));
    }
  }
  cv::Mat grey(h, w, CV_8UC1), valid(h, w, CV_8UC1);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const float d = depth_m.at(x, y);
      const bool ok = std::isfinite(d) && d > 0;
      valid.at<uint8_t>(y, x) = ok ? 1 : 0;
      grey.at<uint8_t>(y, x) =
          ok ? static_cast<uint8_t>(std::lround(255.0 * std::min(1.0, d / max_m))) : 0;
    }
  }
  cv::Mat bgr;
  cv::applyColorMap(grey, bgr, cv::COLORMAP_TURBO);
  core::ImageU8 out(w, h, 3);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const cv::Vec3b c = valid.at<uint8_t>(y, x) ? bgr.at<cv::Vec3b>(y, x) : cv::Vec3b(0, 0, 0);
      for (int k = 0; k < 3; ++k) out.at(x, y, k) = c[2 - k];
    }
  }
  return out;
}

core::ImageU8 ColorizeInstances(const core::ImageU16& instance) {
  core::ImageU8 out(instance.width(), instance.height(), 3);
  for (int y = 0; y < instance.height(); ++y) {
    for (int x = 0; x < instance.width(); ++x) {
      const uint16_t id = instance.at(x, y);
      if (id == scenes::kNoInstance) continue;
      const uint64_t hash = core::HashKey({id});
      const bool actor = id >= scenes::kFirstActorInstance;
      for (int k = 0; k < 3; ++k) {
        const int channel = static_cast<int>((hash >> (8 * k)) & 0xff);
        out.at(x, y, k) =
            static_cast<uint8_t>(actor ? 96 + channel * 159 / 255 : 24 + channel * 72 / 255);
      }
    }
  }
  return out;
}

}  // namespace tofir::eval
