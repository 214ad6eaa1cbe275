// The thermal image's edges as a field the projected ToF edges are scored on (docs/calibration.md
// "Automatic ToF-thermal registration"): the gradient magnitude of the image, normalised per
// frame, then spread by an inverse distance transform so that an edge a few pixels away still
// scores (Levinson & Thrun, "Automatic online calibration of cameras and lasers", RSS 2013).
#pragma once

#include <opencv2/core.hpp>

#include "core/image.h"

namespace tofir::detector {

// Gradient magnitude (Sobel after a 1 px Gaussian) of a thermal image (apparent temperature or
// counts; NaN where invalid) divided by its 99th percentile (at least ten times its median) and
// clipped to [0, 1], so that each frame's strongest edges score alike whatever its contrast and a
// frame of noise scores low. 0 within 2 px of an invalid pixel and where the image is flat.
// CV_32F, H x W.
cv::Mat ThermalEdgeMap(const core::ImageF& thermal);

// D = alpha E + (1 - alpha) max_q E(q) gamma^d(p, q), d the chessboard distance in pixels and
// gamma = exp(-1 / radius_px); alpha = 1/3 as Levinson & Thrun. A larger radius widens the basin
// an optimiser can find the alignment from; a smaller one sharpens it.
cv::Mat InverseDistanceTransform(const cv::Mat& edges, double radius_px);

}  // namespace tofir::detector
