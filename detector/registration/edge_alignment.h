// How well ToF edges line up with thermal edges for a candidate ToF -> thermal extrinsic
// (docs/calibration.md "Automatic ToF-thermal registration"): the ToF edge points of every frame,
// moved into the thermal camera frame and projected through its intrinsics, read the frame's
// smoothed thermal edge field less its mean over the image; the score is their weighted mean.
// Subtracting the mean makes it a correlation: an edge scores only by landing on more thermal
// edge than a random pixel, so a pose cannot gain by bringing more points into the image.
#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "core/camera_model.h"
#include "core/math.h"
#include "detector/registration/tof_edges.h"

namespace tofir::detector {

// One frame's measurements as the registration uses them.
struct RegistrationFrame {
  std::vector<EdgePoint> tof_edges;  // ToF camera frame (tof_edges.h)
  cv::Mat thermal_edges;             // ThermalEdgeMap of the thermal image, CV_32F
};

class EdgeAlignment {
 public:
  // The thermal edge maps smoothed by InverseDistanceTransform(radius_px), less their means.
  // `threads` splits the scoring over frames in fixed chunks, so the score does not depend on it.
  EdgeAlignment(const std::vector<RegistrationFrame>& frames, const core::CameraIntrinsics& thermal,
                double radius_px, int threads);

  // X_TC maps points from the ToF camera frame into the thermal camera frame. Points behind the
  // thermal camera or outside its image read 0 (as a point on an average pixel).
  double Score(const core::Transform& X_TC) const;

 private:
  const std::vector<RegistrationFrame>& frames_;
  core::CameraIntrinsics thermal_;
  std::vector<cv::Mat> fields_;
  double total_weight_ = 0;
  int threads_ = 1;
};

// Bilinear value of a CV_32F field at pixel position (u, v) (pixel centres at integers); 0
// outside the image and on its last row and column.
float SampleBilinear(const cv::Mat& field, double u, double v);

}  // namespace tofir::detector
