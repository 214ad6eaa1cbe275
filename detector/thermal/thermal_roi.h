// What a classifier sees of one ROI (docs/detector.md): the region's intensities inside its
// box, normalised by the segmentation window to [0, 1] (0 outside the region's mask), and the
// mask. The same patch works for radiometric and relative frames.
#pragma once

#include <array>

#include <opencv2/core.hpp>

#include "detector/thermal/thermal_segmentation.h"

namespace tofir::detector {

struct RoiSample {
  cv::Rect box;   // in image pixels
  cv::Mat patch;  // CV_32F (box.height x box.width): (v - lo) / (hi - lo) clamped to [0, 1]
                  // on the region, 0 off it
  cv::Mat mask;   // CV_8U (box.height x box.width), 255 on the region
  int area_px = 0;
};

RoiSample MakeRoiSample(const ThermalIntensity& intensity, const Roi& roi);

// The patch resampled to width x height (bilinear, OpenCV INTER_LINEAR), row-major into `out`
// (width * height floats).
void ResamplePatch(const RoiSample& roi, int width, int height, float* out);

// The five features of the Parzen classifier (Dickens et al.): mean and standard deviation of
// the patch on the region, aspect ratio (height / width of the box), entropy (bits) of a
// 16-bin histogram of the patch on the region, and fill ratio (region pixels / box pixels).
constexpr int kRoiFeatureCount = 5;
using RoiFeatures = std::array<double, kRoiFeatureCount>;
RoiFeatures ComputeRoiFeatures(const RoiSample& roi);

}  // namespace tofir::detector
