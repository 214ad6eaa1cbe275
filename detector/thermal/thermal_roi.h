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

// The ROI seen in a mirror (left and right swapped; same box): people look the same either
// way, so the trainer adds mirror images of the training ROIs.
RoiSample MirrorImage(const RoiSample& roi);

// The patch resampled to width x height (bilinear, OpenCV INTER_LINEAR), row-major into `out`
// (width * height floats).
void ResamplePatch(const RoiSample& roi, int width, int height, float* out);
// The same divided by its peak (brightest value 1; all 0 stays 0): what every classifier sees,
// so that they compare the region's thermal pattern (silhouette, warm skin against cooler
// clothing) and not its temperature level, which moves with the air and rock temperature.
void ResamplePeakNormalised(const RoiSample& roi, int width, int height, float* out);

// The five features of the Parzen classifier (Dickens et al.): mean and standard deviation of
// the patch on the region divided by its peak there, aspect ratio (height / width of the box),
// entropy (bits) of a 16-bin histogram of the peak-divided patch on the region, and fill ratio
// (region pixels / box pixels).
constexpr int kRoiFeatureCount = 5;
using RoiFeatures = std::array<double, kRoiFeatureCount>;
RoiFeatures ComputeRoiFeatures(const RoiSample& roi);

}  // namespace tofir::detector
