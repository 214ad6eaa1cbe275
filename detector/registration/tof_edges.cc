#include "detector/registration/tof_edges.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace tofir::detector {
namespace {

bool Valid(const core::ImageF& points_C, int x, int y) {
  return std::isfinite(points_C.at(x, y, 2));
}

core::Vec3 PointAt(const core::ImageF& points_C, int x, int y) {
  return core::Vec3(points_C.at(x, y, 0), points_C.at(x, y, 1), points_C.at(x, y, 2));
}

bool Trusted(const ToFMeasurements& tof, int x, int y, double min_confidence) {
  return Valid(tof.points_C, x, y) &&
         (tof.confidence.empty() || tof.confidence.at(x, y) >= min_confidence);
}

double Distance(const core::ImageF& points_C, int x, int y) {
  return PointAt(points_C, x, y).norm();
}

// The median of A r^2 over the trusted pixels (0 without amplitude or trusted pixels).
double MedianApparentReflectance(const ToFMeasurements& tof, double min_confidence) {
  std::vector<double> values;
  if (tof.amplitude.empty()) return 0;
  for (int y = 0; y < tof.points_C.height(); ++y) {
    for (int x = 0; x < tof.points_C.width(); ++x) {
      if (!Trusted(tof, x, y, min_confidence)) continue;
      const double r = Distance(tof.points_C, x, y);
      values.push_back(tof.amplitude.at(x, y) * r * r);
    }
  }
  if (values.empty()) return 0;
  std::nth_element(values.begin(), values.begin() + values.size() / 2, values.end());
  return values[values.size() / 2];
}

// The edge rules of ToFEdgeOptions for a pixel p = (x, y) that is trusted and bright enough.
class DepthEdgeRule {
 public:
  DepthEdgeRule(const ToFMeasurements& tof, const ToFEdgeOptions& options)
      : tof_(tof), options_(options) {}

  // The edge point on the boundary towards the first farther neighbour, or false.
  bool Edge(int x, int y, core::Vec3* p_C) const {
    constexpr int kDx[4] = {1, -1, 0, 0}, kDy[4] = {0, 0, 1, -1};
    const double jump = std::max(options_.min_jump_m, options_.relative_jump * Z(x, y));
    for (int k = 0; k < 4; ++k) {
      if (FartherNeighbour(x, y, x + kDx[k], y + kDy[k], jump) &&
          OnSurface(x, y, x - kDx[k], y - kDy[k], jump)) {
        const core::Vec3 ray =
            tof_.intrinsics.RayDirection(core::Vec2(x + 0.5 * kDx[k], y + 0.5 * kDy[k]));
        *p_C = Z(x, y) * ray / ray.z();
        return true;
      }
    }
    return false;
  }

 private:
  double Z(int x, int y) const { return tof_.points_C.at(x, y, 2); }
  bool Inside(int u, int v) const {
    return u >= 0 && v >= 0 && u < tof_.points_C.width() && v < tof_.points_C.height();
  }

  // q = (u, v) is farther than p by more than the jump (and not a wrap), or has no depth for
  // lack of light.
  bool FartherNeighbour(int x, int y, int u, int v, double jump) const {
    if (!Inside(u, v)) return false;
    if (!Valid(tof_.points_C, u, v)) {
      return tof_.offset.empty() || tof_.offset.at(u, v) <= tof_.offset.at(x, y);
    }
    if (!Trusted(tof_, u, v, options_.min_confidence) || Z(u, v) - Z(x, y) <= jump) return false;
    const double d_u = tof_.unambiguous_range_m;
    const double step = Distance(tof_.points_C, u, v) - Distance(tof_.points_C, x, y);
    return !(d_u > 0 && step > d_u - options_.wrap_below_m && step < d_u + options_.wrap_above_m);
  }

  // The neighbour opposite q is on p's surface: p is not a mixed pixel.
  bool OnSurface(int x, int y, int u, int v, double jump) const {
    return Inside(u, v) && Trusted(tof_, u, v, options_.min_confidence) &&
           std::abs(Z(u, v) - Z(x, y)) < 0.5 * jump;
  }

  const ToFMeasurements& tof_;
  const ToFEdgeOptions& options_;
};

// Trusted pixels whose 3 x 3 neighbourhood is trusted too (a gradient there is not an artefact
// of a missing or noisy neighbour).
cv::Mat TrustedInterior(const ToFMeasurements& tof, double min_confidence) {
  cv::Mat trusted(tof.points_C.height(), tof.points_C.width(), CV_8U);
  for (int y = 0; y < trusted.rows; ++y) {
    for (int x = 0; x < trusted.cols; ++x) {
      trusted.at<uint8_t>(y, x) = Trusted(tof, x, y, min_confidence) ? 255 : 0;
    }
  }
  cv::erode(trusted, trusted, cv::Mat::ones(3, 3, CV_8U), cv::Point(-1, -1), 1, cv::BORDER_CONSTANT,
            0);
  return trusted;
}

}  // namespace

std::vector<EdgePoint> DepthEdgePoints(const ToFMeasurements& tof, const ToFEdgeOptions& options) {
  const double min_reflectance =
      options.min_relative_reflectance * MedianApparentReflectance(tof, options.min_confidence);
  const DepthEdgeRule rule(tof, options);
  std::vector<EdgePoint> edges;
  for (int y = 0; y < tof.points_C.height(); ++y) {
    for (int x = 0; x < tof.points_C.width(); ++x) {
      if (!Trusted(tof, x, y, options.min_confidence)) continue;
      if (!tof.amplitude.empty()) {
        const double r = Distance(tof.points_C, x, y);
        if (tof.amplitude.at(x, y) * r * r < min_reflectance) continue;
      }
      core::Vec3 p_C;
      if (rule.Edge(x, y, &p_C)) edges.push_back({p_C, 1.0});
    }
  }
  return edges;
}

std::vector<EdgePoint> AmplitudeEdgePoints(const ToFMeasurements& tof,
                                           const ToFEdgeOptions& options) {
  const cv::Mat trusted = TrustedInterior(tof, options.min_confidence);
  const core::ImageF& amplitude = tof.amplitude;
  // The logarithm makes a reflectance step the same edge at any range and LED angle.
  cv::Mat log_amplitude(amplitude.height(), amplitude.width(), CV_32F);
  for (int y = 0; y < amplitude.height(); ++y) {
    for (int x = 0; x < amplitude.width(); ++x) {
      log_amplitude.at<float>(y, x) = std::log(std::max(amplitude.at(x, y), 1.0f));
    }
  }
  cv::Mat gx, gy, magnitude;
  cv::Sobel(log_amplitude, gx, CV_32F, 1, 0, 3, 1.0 / 8);
  cv::Sobel(log_amplitude, gy, CV_32F, 0, 1, 3, 1.0 / 8);
  cv::magnitude(gx, gy, magnitude);

  std::vector<float> values;
  for (int y = 0; y < magnitude.rows; ++y) {
    for (int x = 0; x < magnitude.cols; ++x) {
      if (trusted.at<uint8_t>(y, x)) values.push_back(magnitude.at<float>(y, x));
    }
  }
  std::vector<EdgePoint> edges;
  const auto keep = static_cast<std::size_t>(options.amplitude_fraction * values.size());
  if (keep == 0) return edges;
  std::nth_element(values.begin(), values.end() - keep, values.end());
  const float threshold = *(values.end() - keep);
  for (int y = 0; y < magnitude.rows; ++y) {
    for (int x = 0; x < magnitude.cols; ++x) {
      if (trusted.at<uint8_t>(y, x) && magnitude.at<float>(y, x) > threshold) {
        edges.push_back({PointAt(tof.points_C, x, y), options.amplitude_weight});
      }
    }
  }
  return edges;
}

std::vector<EdgePoint> ToFEdgePoints(const ToFMeasurements& tof, const ToFEdgeOptions& options) {
  std::vector<EdgePoint> edges = DepthEdgePoints(tof, options);
  if (options.amplitude_weight > 0 && !tof.amplitude.empty()) {
    const std::vector<EdgePoint> more = AmplitudeEdgePoints(tof, options);
    edges.insert(edges.end(), more.begin(), more.end());
  }
  return edges;
}

}  // namespace tofir::detector
