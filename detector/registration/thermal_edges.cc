#include "detector/registration/thermal_edges.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace tofir::detector {
namespace {

// The image as CV_32F with invalid pixels filled by the median (so the filters see no NaN), and
// the mask of those pixels.
cv::Mat FilledImage(const core::ImageF& thermal, cv::Mat* invalid) {
  cv::Mat image(thermal.height(), thermal.width(), CV_32F);
  *invalid = cv::Mat::zeros(image.size(), CV_8U);
  std::vector<float> valid;
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      const float v = thermal.at(x, y);
      image.at<float>(y, x) = v;
      if (std::isfinite(v)) {
        valid.push_back(v);
      } else {
        invalid->at<uint8_t>(y, x) = 255;
      }
    }
  }
  float fill = 0;
  if (!valid.empty()) {
    std::nth_element(valid.begin(), valid.begin() + valid.size() / 2, valid.end());
    fill = valid[valid.size() / 2];
  }
  image.setTo(fill, *invalid);
  return image;
}

float Percentile(const cv::Mat& values, double fraction) {
  std::vector<float> v(values.begin<float>(), values.end<float>());
  if (v.empty()) return 0;
  const std::size_t k = std::min(v.size() - 1, static_cast<std::size_t>(fraction * v.size()));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

}  // namespace

cv::Mat ThermalEdgeMap(const core::ImageF& thermal) {
  cv::Mat invalid;
  cv::Mat image = FilledImage(thermal, &invalid);
  cv::GaussianBlur(image, image, cv::Size(5, 5), 1.0);
  cv::Mat gx, gy, magnitude;
  cv::Sobel(image, gx, CV_32F, 1, 0, 3, 1.0 / 8);
  cv::Sobel(image, gy, CV_32F, 0, 1, 3, 1.0 / 8);
  cv::magnitude(gx, gy, magnitude);
  // The fill makes false steps at the border of invalid regions.
  cv::dilate(invalid, invalid, cv::Mat::ones(5, 5, CV_8U));
  magnitude.setTo(0, invalid);
  // A frame without structure (dense mist, a flat wall) has its 99th percentile in the noise;
  // ten times the median keeps its noise well below 1.
  const float scale = std::max(Percentile(magnitude, 0.99), 10 * Percentile(magnitude, 0.5));
  if (!(scale > 0)) return cv::Mat::zeros(magnitude.size(), CV_32F);
  magnitude *= 1.0f / scale;
  cv::min(magnitude, 1.0f, magnitude);
  return magnitude;
}

cv::Mat InverseDistanceTransform(const cv::Mat& edges, double radius_px) {
  constexpr double kAlpha = 1.0 / 3;
  const float gamma = static_cast<float>(std::exp(-1.0 / radius_px));
  // Each 3 x 3 dilation reaches one pixel further (chessboard distance); beyond
  // radius * ln(100) pixels the spread is under 1 % of the edge.
  const int steps = static_cast<int>(std::ceil(radius_px * std::log(100.0)));
  cv::Mat spread = edges.clone(), grown;
  const cv::Mat kernel = cv::Mat::ones(3, 3, CV_8U);
  for (int i = 0; i < steps; ++i) {
    cv::dilate(spread, grown, kernel);
    cv::max(spread, grown * gamma, spread);
  }
  return kAlpha * edges + (1 - kAlpha) * spread;
}

}  // namespace tofir::detector
