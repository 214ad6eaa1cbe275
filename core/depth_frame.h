// The frame a structured-light depth camera (Kinect v1) delivers (docs/structured_light.md
// (Kinect v1)"): what the sensor gives the detector, no ground truth. Written by
// sensors::StructuredLightCamera (docs/structured_light.md).
//
// The camera measures the disparity d between the projected dot pattern and its reference image
// and reports z = b f / d, with b the projector-camera baseline and f the IR camera's focal
// length in pixels. Disparity comes in steps of disparity_step_px (1/8 px on the Kinect v1), so
// the depth takes only the values b f / (k step), k integer.
#pragma once

#include <cstdint>

#include "core/image.h"

namespace tofir::core {

struct StructuredLightFrame {
  int64_t frame_index = 0;
  double time_s = 0;                 // the time the scene was posed at, s
  double baseline_m = 0;             // b: projector to IR camera along the camera x axis, m
  double focal_px = 0;               // f: IR camera focal length used in z = b f / d, px
  double disparity_step_px = 0;      // disparity quantisation step, px
  double valid_range_m[2] = {0, 0};  // nearest and farthest depth the camera reports, m

  ImageF depth_m;       // z-depth along the optical axis in m (H x W), b f / disparity; NaN where
                        // invalid
  ImageF disparity_px;  // measured disparity in px (H x W), a multiple of disparity_step_px; NaN
                        // where invalid
  ImageU8 valid;        // 1 where depth_m holds a measurement, 0 where invalid (H x W)

  int width() const { return depth_m.width(); }
  int height() const { return depth_m.height(); }
};

}  // namespace tofir::core
