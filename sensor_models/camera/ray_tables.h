// The camera stage shared by every sensor (docs/sensors.md): the unit ray directions, in the
// camera frame (OpenCV: x right, y down, z forward), of the pixel centres and of the pixel
// footprints' corners through the distorted pinhole model (core::CameraIntrinsics::RayDirection),
// tabulated once per camera.
#pragma once

#include <vector>

#include "core/camera_model.h"
#include "core/math.h"

namespace tofir::sensors {

// The pixel centres of the image grown by margin_px on every side (the thermal camera's PSF
// margin): (W + 2 m) x (H + 2 m), row-major, entry (i, j) through image point (i - m, j - m).
std::vector<core::Vec3> PixelCentreDirections(const core::CameraIntrinsics& intrinsics,
                                              int margin_px = 0);

// The footprint corners of that grown image: (W + 2 m + 1) x (H + 2 m + 1), row-major, entry
// (i, j) through image point (i - m - 0.5, j - m - 0.5), so pixel (u, v)'s footprint has the
// corners (u, v), (u + 1, v), (u, v + 1) and (u + 1, v + 1).
std::vector<core::Vec3> FootprintCornerDirections(const core::CameraIntrinsics& intrinsics,
                                                  int margin_px = 0);

}  // namespace tofir::sensors
