#include "detector/thermal/thermal_segmentation.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include <opencv2/imgproc.hpp>

#include "core/error.h"

namespace tofir::detector {
namespace {

constexpr double kKelvinToCelsius = 273.15;

// Median and robust standard deviation (1.4826 MAD) of the finite values, and the 99.5th
// percentile; from a 1-in-4 subsample, which is plenty for a 320 x 240 frame.
struct RobustStats {
  double median = 0, sigma = 0, p995 = 0;
  // The pixel noise alone: 1.4826 MAD of horizontal neighbour differences / sqrt(2). Unlike
  // sigma it ignores the scene's smooth structure (rock gradients, surfaces at air
  // temperature), which dominates sigma in real frames.
  double noise_sigma = 0;
};
RobustStats ComputeRobustStats(const cv::Mat& image) {
  std::vector<float> values, differences;
  values.reserve(image.total() / 4 + 1);
  differences.reserve(image.total() / 4 + 1);
  for (int y = 0; y < image.rows; y += 2) {
    const float* row = image.ptr<float>(y);
    for (int x = 0; x < image.cols; x += 2) {
      if (std::isfinite(row[x])) values.push_back(row[x]);
      if (x + 1 < image.cols && std::isfinite(row[x]) && std::isfinite(row[x + 1])) {
        differences.push_back(std::abs(row[x + 1] - row[x]));
      }
    }
  }
  RobustStats stats;
  if (values.empty()) return stats;
  auto quantile = [](std::vector<float>& v, double q) {
    const std::size_t k = static_cast<std::size_t>(q * (v.size() - 1));
    std::nth_element(v.begin(), v.begin() + k, v.end());
    return static_cast<double>(v[k]);
  };
  stats.p995 = quantile(values, 0.995);
  stats.median = quantile(values, 0.5);
  for (float& v : values) v = std::abs(v - static_cast<float>(stats.median));
  stats.sigma = 1.4826 * quantile(values, 0.5);
  if (!differences.empty()) {
    stats.noise_sigma = 1.4826 * quantile(differences, 0.5) / std::sqrt(2.0);
  }
  return stats;
}

// Window mask: lo <= v <= hi (NaN compares false and stays background).
cv::Mat WindowMask(const cv::Mat& image, double lo, double hi) {
  cv::Mat mask(image.size(), CV_8U);
  const float flo = static_cast<float>(lo), fhi = static_cast<float>(hi);
  for (int y = 0; y < image.rows; ++y) {
    const float* in = image.ptr<float>(y);
    uint8_t* out = mask.ptr<uint8_t>(y);
    for (int x = 0; x < image.cols; ++x) {
      out[x] = (in[x] >= flo && in[x] <= fhi) ? 255 : 0;
    }
  }
  return mask;
}

// The frame mapped linearly to 8 bits over its finite range (for Otsu and Canny); NaN -> 0.
cv::Mat ToEightBit(const cv::Mat& image) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int y = 0; y < image.rows; ++y) {
    const float* row = image.ptr<float>(y);
    for (int x = 0; x < image.cols; ++x) {
      if (std::isfinite(row[x])) {
        lo = std::min(lo, static_cast<double>(row[x]));
        hi = std::max(hi, static_cast<double>(row[x]));
      }
    }
  }
  cv::Mat out(image.size(), CV_8U, cv::Scalar(0));
  if (!(hi > lo)) return out;
  const double scale = 255.0 / (hi - lo);
  for (int y = 0; y < image.rows; ++y) {
    const float* in = image.ptr<float>(y);
    uint8_t* o = out.ptr<uint8_t>(y);
    for (int x = 0; x < image.cols; ++x) {
      o[x] = std::isfinite(in[x]) ? cv::saturate_cast<uint8_t>((in[x] - lo) * scale) : 0;
    }
  }
  return out;
}

void Open(const SegmentationConfig& config, cv::Mat* mask) {
  if (config.opening_px <= 1) return;
  const cv::Mat kernel =
      cv::getStructuringElement(cv::MORPH_RECT, cv::Size(config.opening_px, config.opening_px));
  cv::morphologyEx(*mask, *mask, cv::MORPH_OPEN, kernel);
}

}  // namespace

SegmentationMethod ParseSegmentationMethod(const std::string& name) {
  if (name == "window") return SegmentationMethod::kWindow;
  if (name == "otsu") return SegmentationMethod::kOtsu;
  if (name == "edge") return SegmentationMethod::kEdge;
  throw core::Error("unknown segmentation method '" + name + "' (window, otsu, edge)");
}

const char* SegmentationMethodName(SegmentationMethod method) {
  switch (method) {
    case SegmentationMethod::kWindow:
      return "window";
    case SegmentationMethod::kOtsu:
      return "otsu";
    case SegmentationMethod::kEdge:
      return "edge";
  }
  return "?";
}

void SegmentationConfig::Validate() const {
  if (!(window_min_C < window_max_C)) {
    throw core::Error("segmentation.window_min_C must be below window_max_C");
  }
  if (opening_px < 0 || opening_px > 31) {
    throw core::Error("segmentation.opening_px must be in [0, 31]");
  }
  if (min_area_px < 1) throw core::Error("segmentation.min_area_px must be >= 1");
  if (!(relative_fraction > 0 && relative_fraction < 1)) {
    throw core::Error("segmentation.relative_fraction must be in (0, 1)");
  }
  if (!(relative_sigmas > 0)) throw core::Error("segmentation.relative_sigmas must be > 0");
  if (!(edge_contrast_C > 0)) throw core::Error("segmentation.edge_contrast_C must be > 0");
}

ThermalIntensity MakeIntensity(const cv::Mat& image, bool relative,
                               const SegmentationConfig& config) {
  ThermalIntensity out;
  out.image = image;
  out.relative = relative;
  if (!relative) {
    out.lo = config.window_min_C;
    out.hi = config.window_max_C;
    return out;
  }
  // Relative (AGC) counts keep only the order of temperatures: people are the warm tail above
  // the background, so the window starts well above the pixel noise and a fixed fraction of the
  // way from the median up to the warm tail, and ends at the top of the image. (The spread of
  // the whole image is no measure: in a drift or an office it is the scene's structure, several
  // kelvin, and six of it put the window above every person.)
  const RobustStats stats = ComputeRobustStats(image);
  out.lo = stats.median + std::max(config.relative_sigmas * stats.noise_sigma,
                                   config.relative_fraction * (stats.p995 - stats.median));
  double hi = out.lo + 1;
  cv::minMaxLoc(image, nullptr, &hi);
  out.hi = std::max(hi, out.lo + 1e-3);
  return out;
}

ThermalIntensity MakeIntensity(const core::ThermalFrame& frame, const SegmentationConfig& config) {
  if (frame.mode == core::ThermalMode::kRadiometric) {
    if (frame.temperature_K.empty()) throw core::Error("radiometric thermal frame has no image");
    cv::Mat kelvin(frame.height(), frame.width(), CV_32F,
                   const_cast<float*>(frame.temperature_K.data()));
    cv::Mat celsius;
    kelvin.convertTo(celsius, CV_32F, 1.0, -kKelvinToCelsius);
    return MakeIntensity(celsius, false, config);
  }
  if (frame.counts.empty()) throw core::Error("relative thermal frame has no counts");
  cv::Mat counts(frame.height(), frame.width(), CV_16U, const_cast<uint16_t*>(frame.counts.data()));
  cv::Mat values;
  counts.convertTo(values, CV_32F);
  return MakeIntensity(values, true, config);
}

cv::Mat ForegroundMask(const ThermalIntensity& intensity, const SegmentationConfig& config) {
  const cv::Mat& image = intensity.image;
  TOFIR_CHECK(image.type() == CV_32F);
  cv::Mat mask;
  switch (config.method) {
    case SegmentationMethod::kWindow:
      mask = WindowMask(image, intensity.lo, intensity.hi);
      break;
    case SegmentationMethod::kOtsu: {
      // Otsu (1979) on the 8-bit histogram: the class split that maximises between-class
      // variance; everything above the split is foreground.
      const cv::Mat eight = ToEightBit(image);
      cv::threshold(eight, mask, 0, 255, cv::THRESH_BINARY | cv::THRESH_OTSU);
      break;
    }
    case SegmentationMethod::kEdge: {
      // Regions clearly warmer than the background (median + contrast), cut along Canny edges
      // so that each region is bounded by strong edges where they exist.
      const RobustStats stats = ComputeRobustStats(image);
      const double contrast = intensity.relative
                                  ? config.relative_sigmas * std::max(stats.sigma, 1e-6)
                                  : config.edge_contrast_C;
      mask = WindowMask(image, stats.median + contrast, std::numeric_limits<double>::infinity());
      cv::Mat edges;
      cv::Canny(ToEightBit(image), edges, 20, 60);
      mask.setTo(0, edges);
      break;
    }
  }
  Open(config, &mask);
  return mask;
}

namespace {

// One horizontal run of foreground pixels [x0, x1] in row y.
struct Run {
  int y, x0, x1;
};

int FindRoot(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];  // path halving
    i = parent[i];
  }
  return i;
}

// 8-connected components of a sparse binary mask by run-length labelling (runs joined by
// union-find where they touch a run of the row above, diagonals included). The foreground of
// a thermal frame is a few per cent of its pixels, so this does far less work than a labelling
// of every pixel. Components are numbered by their first pixel in raster order.
std::vector<Roi> Components(const cv::Mat& mask, int min_area_px) {
  std::vector<Run> runs;
  std::vector<int> row_begin(mask.rows + 1, 0);
  for (int y = 0; y < mask.rows; ++y) {
    row_begin[y] = static_cast<int>(runs.size());
    const uint8_t* row = mask.ptr<uint8_t>(y);
    int x = 0;
    while (x < mask.cols) {
      // Skip background eight bytes at a time.
      while (x + 8 <= mask.cols) {
        uint64_t word;
        std::memcpy(&word, row + x, 8);
        if (word != 0) break;
        x += 8;
      }
      while (x < mask.cols && row[x] == 0) ++x;
      if (x >= mask.cols) break;
      const int x0 = x;
      while (x < mask.cols && row[x] != 0) ++x;
      runs.push_back({y, x0, x - 1});
    }
  }
  row_begin[mask.rows] = static_cast<int>(runs.size());

  std::vector<int> parent(runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i) parent[i] = static_cast<int>(i);
  for (int y = 1; y < mask.rows; ++y) {
    int p = row_begin[y - 1];
    const int p_end = row_begin[y];
    for (int r = row_begin[y]; r < row_begin[y + 1]; ++r) {
      // Runs above that touch [x0 - 1, x1 + 1].
      while (p < p_end && runs[p].x1 < runs[r].x0 - 1) ++p;
      for (int q = p; q < p_end && runs[q].x0 <= runs[r].x1 + 1; ++q) {
        const int a = FindRoot(parent, r), b = FindRoot(parent, q);
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
      }
    }
  }

  // Statistics per component, numbered by first run (= first pixel in raster order).
  std::vector<int> component(runs.size(), -1), index_of_root(runs.size(), -1);
  struct Stats {
    int x0, y0, x1, y1, area;
  };
  std::vector<Stats> stats;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const int root = FindRoot(parent, static_cast<int>(i));
    if (index_of_root[root] < 0) {
      index_of_root[root] = static_cast<int>(stats.size());
      stats.push_back({runs[i].x0, runs[i].y, runs[i].x1, runs[i].y, 0});
    }
    const int c = index_of_root[root];
    component[i] = c;
    Stats& s = stats[c];
    s.x0 = std::min(s.x0, runs[i].x0);
    s.x1 = std::max(s.x1, runs[i].x1);
    s.y1 = std::max(s.y1, runs[i].y);
    s.area += runs[i].x1 - runs[i].x0 + 1;
  }
  std::vector<Roi> rois;
  std::vector<int> roi_of(stats.size(), -1);
  for (std::size_t c = 0; c < stats.size(); ++c) {
    const Stats& s = stats[c];
    if (s.area < min_area_px) continue;
    roi_of[c] = static_cast<int>(rois.size());
    Roi roi;
    roi.box = cv::Rect(s.x0, s.y0, s.x1 - s.x0 + 1, s.y1 - s.y0 + 1);
    roi.area_px = s.area;
    roi.mask = cv::Mat(roi.box.size(), CV_8U, cv::Scalar(0));
    rois.push_back(std::move(roi));
  }
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const int r = roi_of[component[i]];
    if (r < 0) continue;
    Roi& roi = rois[r];
    uint8_t* row = roi.mask.ptr<uint8_t>(runs[i].y - roi.box.y);
    std::memset(row + runs[i].x0 - roi.box.x, 255, runs[i].x1 - runs[i].x0 + 1);
  }
  return rois;
}

}  // namespace

std::vector<Roi> Segment(const ThermalIntensity& intensity, const SegmentationConfig& config) {
  return Components(ForegroundMask(intensity, config), config.min_area_px);
}

}  // namespace tofir::detector
