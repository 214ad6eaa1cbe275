// The edges a ToF frame measures, as points in its camera frame, for registering it with a
// thermal camera (docs/calibration.md "Automatic ToF-thermal registration"): depth
// discontinuities, where the nearer pixel of a jump lies on an occluding contour that the thermal
// image also sees as an outline against the background, and optionally amplitude (NIR
// reflectance) edges. Measurements only: the points come through the believed intrinsics.
#pragma once

#include <vector>

#include "core/camera_model.h"
#include "core/image.h"
#include "core/math.h"

namespace tofir::detector {

// What a ToF frame measured, H x W each.
struct ToFMeasurements {
  core::CameraIntrinsics intrinsics;  // believed
  core::ImageF points_C;              // H x W x 3, camera frame, m; NaN where invalid
  // Any linear unit (electrons, DN); empty: no reflectance test and no amplitude edges.
  core::ImageF amplitude;
  core::ImageF confidence;  // [0, 1]; empty: every valid pixel trusted
  // B, the mean of the four buckets (any linear unit): tells a pixel invalid for lack of light
  // from a saturated one. Empty: every invalid pixel is taken for lack of light.
  core::ImageF offset;
  // c / (2 f): readings wrap at this distance. 0: unknown.
  double unambiguous_range_m = 0;
};

struct EdgePoint {
  // Camera frame (OpenCV axes), m. A depth edge lies on the boundary between p and q: on the
  // ray through the point halfway between their pixel centres, at p's depth (p's own centre is
  // half a pixel inside the object, which would bias the alignment towards the larger side).
  core::Vec3 p_C = core::Vec3::Zero();
  double weight = 1;
};

// A depth edge is a trusted pixel p, on a surface, beside a farther neighbour q. Single-frequency
// readings wrap, and in a long drift most jumps are wraps (a wall crossing c / 2f reads 0 beyond
// it) or bright surfaces beyond c / 2f read as near: their points would sit at the wrong depth,
// and the parallax between the cameras makes that a shift in the thermal image. So:
// - p is trusted: its confidence is at least min_confidence, and its apparent reflectance
//   A r^2 is at least min_relative_reflectance times the frame's median over trusted pixels
//   (a surface beyond c / 2f read as near has a far smaller A r^2 than one really there);
// - p is on a surface: the neighbour opposite q is trusted and within half the jump of p (not a
//   mixed pixel between foreground and background);
// - q is farther by more than max(min_jump_m, relative_jump * z) and trusted, but not by about
//   c / 2f (a wrap), or q has no depth and received less light than p (nothing within range; a
//   saturated q received more).
struct ToFEdgeOptions {
  // SNR^2 / (SNR^2 + 10^2), docs/tof.md: 0.8 is a phase SNR of 20, a depth sigma of about 4 cm
  // at 30 MHz.
  double min_confidence = 0.8;
  double min_relative_reflectance = 0.3;
  double min_jump_m = 0.3;
  double relative_jump = 0.1;
  // A jump of unambiguous_range_m - wrap_below_m .. + wrap_above_m is taken for a wrap.
  double wrap_below_m = 1.0;
  double wrap_above_m = 0.5;
  // Amplitude edges: the strongest `amplitude_fraction` of the trusted pixels' log-amplitude
  // gradients (confidence only), each weighted `amplitude_weight` (a depth edge weighs 1). 0 leaves
  // them out.
  double amplitude_weight = 0;
  double amplitude_fraction = 0.05;
};

std::vector<EdgePoint> DepthEdgePoints(const ToFMeasurements& tof, const ToFEdgeOptions& options);
std::vector<EdgePoint> AmplitudeEdgePoints(const ToFMeasurements& tof,
                                           const ToFEdgeOptions& options);
// Depth edges, then amplitude edges when options.amplitude_weight > 0 and tof.amplitude is given.
std::vector<EdgePoint> ToFEdgePoints(const ToFMeasurements& tof, const ToFEdgeOptions& options);

}  // namespace tofir::detector
