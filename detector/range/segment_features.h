// Step 3 of the range detector (docs/range_detector.md): the features of one scan-line segment
// (scan_segments.h), after the Stanford range + IR detector. Shape, in the ToF camera frame C
// (x right, y down, z along the optical axis), with t the coordinate along the scan (x for a
// row, y for a column) and the segment's span [t_first, t_last] cut into kDepthSamples equal
// bins:
//   depth_0..9   the mean z of the points in each bin (a rect kernel in metric space, so a shape
//                gives the same samples at any range; an empty bin is interpolated from its
//                nearest filled ones), less the samples' mean; each sample sits at u_k, the mean
//                t of its bin's points less the span's centre (an empty bin: its centre)
//   width        the 3D distance from the first point to the last
//   line_*       slope and intercept of the least-squares line through the samples (u_k, s_k)
//   quad_*       the quadratic's coefficients (u², u, 1) through the same samples
//   halves_angle the angle between the lines through samples 0-4 and 5-9: pi for a flat
//                segment, less for a shape bulging towards the camera, more for a hollow
// Infrared, through the believed ToF-to-thermal calibration (each point projected into the
// thermal image, nearest pixel):
//   ir_mean      the mean brightness at the points (K radiometric, counts relative)
//   ir_norm      (ir_mean - image mean) / image variance (the paper's normalisation against the
//                camera's drift)
//   ir_hist_0..4 the fractions of points whose brightness, in image standard deviations from the
//                image mean, falls below -1, in [-1, 0), [0, 1), [1, 2), at or above 2 (a half-
//                covered person reads half dark, half bright)
//   ir_coverage  the fraction of points inside the thermal image (0: no infrared features, all
//                others 0)
// Squared, for the logistic regression's two-sided boundaries: width², ir_norm² (the raw
// brightness's square is nearly linear over a scene's range).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/calibration.h"
#include "core/image.h"
#include "core/thermal_frame.h"
#include "detector/range/scan_segments.h"

namespace tofir::detector {

constexpr int kDepthSamples = 10;

enum class RangeFeatureSet { kShape, kShapeAndInfrared };

// The features' names in vector order.
std::vector<std::string> SegmentFeatureNames(RangeFeatureSet set);

// The thermal image the infrared features read, with what the projection needs.
struct InfraredImage {
  core::SensorCalibration thermal;  // believed
  // ToF camera frame into the thermal camera frame (believed).
  core::Transform X_TC = core::Transform::Identity();
  core::ImageF brightness;        // K (radiometric) or counts (relative)
  double mean = 0, variance = 0;  // over the image's finite pixels

  // From a thermal frame and the believed calibrations of the ToF and the thermal camera.
  static InfraredImage FromFrame(const core::ThermalFrame& frame,
                                 const core::SensorCalibration& tof,
                                 const core::SensorCalibration& thermal);
  // The same into `into`, whose brightness buffer a sequence of frames reuses.
  static void FromFrame(const core::ThermalFrame& frame, const core::SensorCalibration& tof,
                        const core::SensorCalibration& thermal, InfraredImage* into);
};

// The feature vector of a segment of points_C (H x W x 3); `infrared` is required for
// kShapeAndInfrared and ignored otherwise.
Eigen::VectorXd SegmentFeatures(const core::ImageF& points_C, const ScanSegment& segment,
                                RangeFeatureSet set, const InfraredImage* infrared);

// The brightness each pixel of points_C sees through the registration (H x W): the value at the
// nearest thermal pixel of its point's projection, NaN where the point is invalid, projects
// outside the image or onto a non-finite value, and everywhere without a thermal frame. The
// infrared features read these samples; a frame's detector computes them once for its row and
// its column segments alike.
core::ImageF InfraredSamples(const core::ImageF& points_C, const InfraredImage& infrared);
// The same into `samples`, whose buffer a sequence of frames reuses.
void InfraredSamples(const core::ImageF& points_C, const InfraredImage& infrared,
                     core::ImageF* samples);

// The same feature vector with the infrared samples of points_C computed beforehand
// (InfraredSamples of the same points_C and `infrared`; unread for kShape).
Eigen::VectorXd SegmentFeatures(const core::ImageF& points_C, const ScanSegment& segment,
                                RangeFeatureSet set, const InfraredImage* infrared,
                                const core::ImageF& infrared_samples);
// The same into `features`, whose storage a sequence of segments reuses.
void SegmentFeatures(const core::ImageF& points_C, const ScanSegment& segment, RangeFeatureSet set,
                     const InfraredImage* infrared, const core::ImageF& infrared_samples,
                     Eigen::VectorXd* features);

}  // namespace tofir::detector
