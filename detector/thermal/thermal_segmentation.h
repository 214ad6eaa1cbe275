// Thermal ROI segmentation (Dickens et al., docs/detector.md): regions of a thermal frame
// that could be a person. Three methods:
//   window  apparent temperature inside [window_min_C, window_max_C] (default 26.8-37 C), a
//           morphological opening against noise, then 8-connected components (the paper's
//           choice); for relative (uncalibrated) frames the window adapts to the image;
//   otsu    Otsu's threshold on the frame's histogram (the paper's first baseline: it assumes
//           two modes, but a uniform rock background makes the histogram unimodal);
//   edge    intensity regions bounded by Canny edges (the second baseline: edges are
//           incomplete and clothing adds edges across bodies).
//
// | parameter            | units | default | meaning                                         |
// |----------------------|-------|---------|-------------------------------------------------|
// | window_min_C         | C     | 26.8    | lower bound of the temperature window           |
// | window_max_C         | C     | 37      | upper bound                                     |
// | opening_px           | px    | 3       | side of the square opening kernel (0: none)     |
// | min_area_px          | px    | 6       | smaller components are dropped                  |
// | relative_sigmas      | -     | 6       | relative: lower bound >= median + k * noise s   |
// | relative_fraction    | -     | 0.35    | relative: ... and >= median + f (p99.5 - median)|
// | edge_contrast        | C     | 2       | edge: region threshold above the median         |
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/thermal_frame.h"

namespace tofir::detector {

enum class SegmentationMethod { kWindow, kOtsu, kEdge };
// "window" | "otsu" | "edge"; core::Error listing the names otherwise.
SegmentationMethod ParseSegmentationMethod(const std::string& name);
const char* SegmentationMethodName(SegmentationMethod method);

struct SegmentationConfig {
  SegmentationMethod method = SegmentationMethod::kWindow;
  double window_min_C = 26.8;
  double window_max_C = 37.0;
  int opening_px = 3;
  int min_area_px = 6;
  double relative_sigmas = 6.0;
  double relative_fraction = 0.35;
  double edge_contrast_C = 2.0;
  // Throws core::Error naming the field when out of range.
  void Validate() const;
};

// The image the segmentation works on: apparent temperature in C (radiometric) or AGC counts
// (relative), and the intensity window [lo, hi] that maps a region's values to [0, 1].
struct ThermalIntensity {
  cv::Mat image;  // CV_32F (H x W); NaN where invalid
  double lo = 0, hi = 1;
  bool relative = false;
};
// Wraps (radiometric: converts K to C) the frame; relative frames get the adaptive window.
ThermalIntensity MakeIntensity(const core::ThermalFrame& frame, const SegmentationConfig& config);
// The same from a bare image: radiometric temperatures in C, or relative counts.
ThermalIntensity MakeIntensity(const cv::Mat& image, bool relative,
                               const SegmentationConfig& config);

// One region of interest.
struct Roi {
  cv::Rect box;  // bounding box in image pixels
  cv::Mat mask;  // CV_8U (box.height x box.width): 255 on the region's pixels, 0 elsewhere
  int area_px = 0;
};

// Segments an intensity image with config.method. Regions come in the order of their first pixel
// in raster order (deterministic).
std::vector<Roi> Segment(const ThermalIntensity& intensity, const SegmentationConfig& config);

// The binary foreground before connected components (for reports): CV_8U (H x W), 0 / 255.
cv::Mat ForegroundMask(const ThermalIntensity& intensity, const SegmentationConfig& config);

}  // namespace tofir::detector
