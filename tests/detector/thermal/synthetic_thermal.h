// Analytic thermal images for detector tests and benchmarks: rock at a uniform temperature with
// NETD-like noise, people drawn as head, torso, arms and legs (skin and clothing temperatures),
// and warm objects that are not people (boxes, pipes, lamps, groups, partial people).
#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "core/rng.h"
#include "detector/thermal/thermal_classifier.h"
#include "detector/thermal/thermal_roi.h"
#include "detector/thermal/thermal_segmentation.h"

namespace tofir::detector::testing {

// Background in C (H x W) with Gaussian noise of sigma_K (deterministic for a seed).
inline cv::Mat RockFrame(int width, int height, double rock_C, double sigma_K, uint64_t seed) {
  cv::Mat image(height, width, CV_32F);
  core::Rng rng(seed, core::Stream::kSensorNoise);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      image.at<float>(y, x) = static_cast<float>(rock_C + sigma_K * rng.Normal());
    }
  }
  return image;
}

inline void FillRect(cv::Mat* image, int x, int y, int w, int h, double value_C) {
  const cv::Rect r = cv::Rect(x, y, w, h) & cv::Rect(0, 0, image->cols, image->rows);
  (*image)(r).setTo(value_C);
}

// A standing person of `height` px with feet centred at (cx, feet_y).
inline void DrawPerson(cv::Mat* image, int cx, int feet_y, int height, double skin_C,
                       double cloth_C, double arm_spread = 0.0) {
  const int top = feet_y - height;
  const int head = std::max(3, height * 13 / 100);
  const int torso_w = std::max(3, height * 25 / 100);
  const int torso_h = height * 35 / 100;
  const int leg_w = std::max(3, height * 9 / 100);
  const int arm_w = std::max(3, height * 6 / 100);
  FillRect(image, cx - head / 2, top, head, head, skin_C);
  const int torso_y = top + head;
  FillRect(image, cx - torso_w / 2, torso_y, torso_w, torso_h, cloth_C);
  const int arm_x = static_cast<int>(arm_spread * arm_w);
  FillRect(image, cx - torso_w / 2 - arm_w - arm_x, torso_y, arm_w, torso_h * 9 / 10, cloth_C);
  FillRect(image, cx + torso_w / 2 + arm_x, torso_y, arm_w, torso_h * 9 / 10, cloth_C);
  const int legs_y = torso_y + torso_h;
  const int legs_h = feet_y - legs_y;
  FillRect(image, cx - torso_w / 2, legs_y, leg_w, legs_h, cloth_C);
  FillRect(image, cx + torso_w / 2 - leg_w, legs_y, leg_w, legs_h, cloth_C);
}

// One labelled ROI: an object drawn alone on rock, segmented with the window; the largest ROI.
// Kinds 0-1 are single people (label 1); 2-7 are not (warm box, pipe, lamp, group of two,
// partial person, machine with a gradient).
inline bool MakeSyntheticRoi(uint64_t seed, int index, RoiSample* out, int* label) {
  core::Rng rng(core::HashKey({seed, static_cast<uint64_t>(index), 77}));
  const int kind = static_cast<int>(rng.Below(8));
  cv::Mat image =
      RockFrame(96, 128, 25.0, 0.05, core::HashKey({seed, static_cast<uint64_t>(index)}));
  const int height = 30 + static_cast<int>(rng.Below(70));
  const double skin = rng.Uniform(32.5, 35.0), cloth = rng.Uniform(28.0, 32.5);
  const int cx = 48, feet = 118;
  *label = kind <= 1 ? 1 : 0;
  switch (kind) {
    case 0:
    case 1:
      DrawPerson(&image, cx, feet, height, skin, cloth, kind == 1 ? rng.Uniform(0, 1.5) : 0.0);
      break;
    case 2: {  // warm box of any aspect
      const int w = 6 + static_cast<int>(rng.Below(50)), h = 6 + static_cast<int>(rng.Below(60));
      FillRect(&image, cx - w / 2, feet - h, w, h, rng.Uniform(28, 36));
      break;
    }
    case 3: {  // horizontal pipe
      const int w = 30 + static_cast<int>(rng.Below(60)), h = 3 + static_cast<int>(rng.Below(6));
      FillRect(&image, cx - w / 2, 60, w, h, rng.Uniform(28, 36));
      break;
    }
    case 4: {  // lamp: a warm disc
      const int r = 3 + static_cast<int>(rng.Below(10));
      cv::circle(image, cv::Point(cx, 60), r, cv::Scalar(rng.Uniform(30, 36.5)), cv::FILLED);
      break;
    }
    case 5:  // two people side by side (a group)
      DrawPerson(&image, cx - height / 6, feet, height, skin, cloth);
      DrawPerson(&image, cx + height / 6, feet, height * 9 / 10, skin, cloth);
      break;
    case 6:  // partial person: the upper body only (cut by an occluder)
      DrawPerson(&image, cx, feet, height, skin, cloth);
      FillRect(&image, 0, feet - height / 2, 96, 128, 25.0);
      break;
    case 7: {  // machine with a vertical temperature gradient
      const int w = 20 + static_cast<int>(rng.Below(50)), h = 10 + static_cast<int>(rng.Below(40));
      const double t0 = rng.Uniform(27, 31), t1 = rng.Uniform(32, 36);
      for (int y = 0; y < h; ++y)
        FillRect(&image, cx - w / 2, feet - h + y, w, 1, t0 + (t1 - t0) * y / h);
      break;
    }
  }
  SegmentationConfig config;
  const ThermalIntensity intensity = MakeIntensity(image, false, config);
  std::vector<Roi> rois = Segment(intensity, config);
  if (rois.empty()) return false;
  std::size_t best = 0;
  for (std::size_t i = 1; i < rois.size(); ++i) {
    if (rois[i].area_px > rois[best].area_px) best = i;
  }
  *out = MakeRoiSample(intensity, rois[best]);
  return true;
}

inline LabelledRois SyntheticRois(uint64_t seed, int count) {
  LabelledRois set;
  for (int i = 0; static_cast<int>(set.rois.size()) < count; ++i) {
    RoiSample roi;
    int label = 0;
    if (!MakeSyntheticRoi(seed, i, &roi, &label)) continue;
    set.rois.push_back(roi);
    set.labels.push_back(label);
  }
  return set;
}

}  // namespace tofir::detector::testing
