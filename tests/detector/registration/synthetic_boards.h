// An analytic scene for the registration tests: fronto-parallel warm boards at 1.5-4.5 m in front
// of a cold, far background (beyond the ToF's range: no depth), seen by a ToF camera (SR4000
// intrinsics) and a thermal camera (A300) placed by X_CT (thermal camera in the ToF frame). Both
// images are ray-cast exactly: the ToF per pixel centre, the thermal image averaged over 4 x 4
// rays per pixel (a box PSF), so an edge falls where the geometry puts it.
#pragma once

#include <cstdint>
#include <vector>

#include "core/camera_model.h"
#include "core/math.h"
#include "detector/registration/edge_alignment.h"
#include "detector/registration/tof_edges.h"

namespace tofir::detector {

struct Board {
  double x_m, y_m, z_m;       // centre in the ToF frame
  double half_w_m, half_h_m;  // half width, half height
  double temperature_K;
};

core::CameraIntrinsics ToFIntrinsics();
core::CameraIntrinsics ThermalIntrinsics();

// Six boards per frame, drawn from core::UniformAt keyed by (seed, frame).
std::vector<Board> RandomBoards(uint64_t seed, int frame);

ToFMeasurements RenderToF(const std::vector<Board>& boards);
core::ImageF RenderThermal(const std::vector<Board>& boards, const core::Transform& X_CT);

// The frames' edges as RefineExtrinsics takes them.
std::vector<RegistrationFrame> SyntheticFrames(int count, const core::Transform& X_CT);

}  // namespace tofir::detector
