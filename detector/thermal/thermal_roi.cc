#include "detector/thermal/thermal_roi.h"

#include <algorithm>
#include <cmath>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace tofir::detector {

RoiSample MakeRoiSample(const ThermalIntensity& intensity, const Roi& roi) {
  RoiSample sample;
  sample.box = roi.box;
  sample.mask = roi.mask;
  sample.area_px = roi.area_px;
  sample.patch = cv::Mat(roi.box.size(), CV_32F);
  const float lo = static_cast<float>(intensity.lo);
  const float scale = static_cast<float>(1.0 / (intensity.hi - intensity.lo));
  for (int y = 0; y < roi.box.height; ++y) {
    const float* in = intensity.image.ptr<float>(roi.box.y + y) + roi.box.x;
    const uint8_t* m = roi.mask.ptr<uint8_t>(y);
    float* out = sample.patch.ptr<float>(y);
    for (int x = 0; x < roi.box.width; ++x) {
      const float v = std::clamp((in[x] - lo) * scale, 0.0f, 1.0f);
      out[x] = (m[x] != 0 && std::isfinite(in[x])) ? v : 0.0f;
    }
  }
  return sample;
}

RoiSample MirrorImage(const RoiSample& roi) {
  RoiSample mirrored;  // fresh images: a copy of roi would share (and flip) its pixels
  mirrored.box = roi.box;
  mirrored.area_px = roi.area_px;
  cv::flip(roi.patch, mirrored.patch, 1);
  cv::flip(roi.mask, mirrored.mask, 1);
  return mirrored;
}

void ResamplePatch(const RoiSample& roi, int width, int height, float* out) {
  cv::Mat dst(height, width, CV_32F, out);
  cv::resize(roi.patch, dst, dst.size(), 0, 0, cv::INTER_LINEAR);
}

void ResamplePeakNormalised(const RoiSample& roi, int width, int height, float* out) {
  ResamplePatch(roi, width, height, out);
  const int n = width * height;
  const float peak = *std::max_element(out, out + n);
  if (peak > 0) {
    for (int i = 0; i < n; ++i) out[i] /= peak;
  }
}

namespace {

// The largest patch value on the region (0 for an empty or all-0 region).
float PeakOnRegion(const RoiSample& roi) {
  float peak = 0;
  for (int y = 0; y < roi.patch.rows; ++y) {
    const float* p = roi.patch.ptr<float>(y);
    const uint8_t* m = roi.mask.ptr<uint8_t>(y);
    for (int x = 0; x < roi.patch.cols; ++x) {
      if (m[x] != 0) peak = std::max(peak, p[x]);
    }
  }
  return peak;
}

}  // namespace

RoiFeatures ComputeRoiFeatures(const RoiSample& roi) {
  constexpr int kBins = 16;
  int histogram[kBins] = {};
  double sum = 0, sum2 = 0;
  int n = 0;
  const float peak = PeakOnRegion(roi);
  const float scale = peak > 0 ? 1.0f / peak : 0.0f;
  for (int y = 0; y < roi.patch.rows; ++y) {
    const float* p = roi.patch.ptr<float>(y);
    const uint8_t* m = roi.mask.ptr<uint8_t>(y);
    for (int x = 0; x < roi.patch.cols; ++x) {
      if (m[x] == 0) continue;
      const float v = std::min(1.0f, p[x] * scale);
      sum += v;
      sum2 += static_cast<double>(v) * v;
      ++histogram[std::min(kBins - 1, static_cast<int>(v * kBins))];
      ++n;
    }
  }
  RoiFeatures f{};
  if (n == 0) return f;
  const double mean = sum / n;
  f[0] = mean;
  f[1] = std::sqrt(std::max(0.0, sum2 / n - mean * mean));
  f[2] = static_cast<double>(roi.box.height) / roi.box.width;
  double entropy = 0;
  for (int count : histogram) {
    if (count == 0) continue;
    const double p = static_cast<double>(count) / n;
    entropy -= p * std::log2(p);
  }
  f[3] = entropy;
  f[4] = static_cast<double>(n) / (static_cast<double>(roi.box.width) * roi.box.height);
  return f;
}

}  // namespace tofir::detector
