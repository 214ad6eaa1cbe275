// The ToF point cloud (<sensor>_points.ply, docs/tof.md "Outputs") and the ground-truth phase
// wrapping of its points: a point is wrapped when the true distance at its pixel centre lies
// beyond the unambiguous range c / (2 f_mod), so that the measured distance is folded back.
#pragma once

#include <ostream>

#include "core/image.h"
#include "core/tof_frame.h"

namespace tofir::sensors {

// The pixels with a point: exactly the non-zero pixels of <sensor>_depth_mm.png (a measured
// distance whose z-depth rounds to at least 1 mm; a phase of exactly 0 measures 0 m: no point).
core::ImageU8 PointMask(const core::ToFFrame& frame);

// Whether the true distance (ground truth, radial, m; NaN where nothing was hit) lies beyond the
// frame's unambiguous range.
bool TrulyWrapped(const core::ToFFrame& frame, float true_distance_m);

// The points of a frame and how many of them are wrapped (TrulyWrapped).
struct PhaseWrapping {
  int points = 0;
  int wrapped = 0;
};
PhaseWrapping CountPhaseWrapping(const core::ToFFrame& frame, const core::ImageF& true_distance_m);

// Binary little-endian PLY of the PointMask pixels in image row order: float x, y, z (camera
// frame, m), float amplitude (demodulated amplitude A, electrons), float confidence ([0, 1]) and
// uchar wrapped (1: TrulyWrapped). `true_distance_m` is the ground truth of the same camera.
void WritePointCloudPly(const core::ToFFrame& frame, const core::ImageF& true_distance_m,
                        std::ostream& out);

}  // namespace tofir::sensors
