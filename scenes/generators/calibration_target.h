// The simulated calibration target (docs/calibration.md): a flat checkerboard whose
// ink squares are darker in NIR and warmer in LWIR than its paper squares, as the Stanford group
// heated a printed board so that one target serves the ToF and the thermal camera. It is one
// rigid Actor (kind kProp) with two parts, "paper" and "ink", so a study can pose it anywhere
// with a WorldPose and reuse one RayScene for every pose.
//
//   parameter               units  default  meaning
//   inner_rows              -      5        inner corners along the board's y (OpenCV rows)
//   inner_cols              -      7        inner corners along the board's x (OpenCV cols)
//   square_m                m      0.04     side of one square
//   border_m                m      0.04     white (paper) quiet zone around the squares
//   paper_reflectance_nir   -      0.8      850 nm albedo of the paper
//   ink_reflectance_nir     -      0.05     850 nm albedo of the ink (black toner)
//   paper_emissivity        -      0.90     LWIR emissivity of the paper
//   ink_emissivity          -      0.95     LWIR emissivity of the ink
//   paper_temperature_K     K      298.15   fixed temperature of the paper (25 C)
//   ink_temperature_K       K      308.15   fixed temperature of the ink (35 C; heated board)
//
// The board has (inner_rows + 1) x (inner_cols + 1) squares; the top-left square (most -x,
// most +y) is ink. Target frame T: origin at the board centre, the board in the plane z = 0
// facing +z (the cameras must look along -z of T), x along the rows, y along the columns.
// Inner corner (r, c) lies at ((c - (cols - 1) / 2) s, ((rows - 1) / 2 - r) s, 0): row 0 is at
// +y, so a camera looking at the board upright (T's y up in the image) sees row 0 at the top and
// corners in OpenCV's row-major order, left to right.
//
// Heat diffusion: the materials have one fixed temperature each, so the rendered LWIR pattern
// has sharp edges. The blur that heat conduction in the paper gives a real heated board is
// applied by the caller in image space (eval/studies/calibration_study.h).
#pragma once

#include <array>
#include <vector>

#include "core/math.h"
#include "scenes/world/world.h"

namespace tofir::scenes {

struct CalibrationTargetSpec {
  int inner_rows = 5;
  int inner_cols = 7;
  double square_m = 0.04;
  double border_m = 0.04;
  double paper_reflectance_nir = 0.8;
  double ink_reflectance_nir = 0.05;
  double paper_emissivity = 0.90;
  double ink_emissivity = 0.95;
  double paper_temperature_K = 298.15;
  double ink_temperature_K = 308.15;

  // core::Error naming the parameter when a value is out of range (2..50 inner corners each
  // way, sizes > 0, reflectances and emissivities in [0, 1], temperatures in (0, 1000) K).
  void Validate() const;
  // Full extents of the board, border included, along T's x and y, m.
  double width_m() const { return (inner_cols + 1) * square_m + 2 * border_m; }
  double height_m() const { return (inner_rows + 1) * square_m + 2 * border_m; }
};

// The inner corners in the target frame T, row-major ((r, c) at index r * inner_cols + c), m.
std::vector<core::Vec3> CalibrationTargetCorners(const CalibrationTargetSpec& spec);
// The four outer corners of the board (border included) in the target frame T, m.
std::array<core::Vec3, 4> CalibrationTargetOutline(const CalibrationTargetSpec& spec);

// The board's two meshes in the target frame T (plane z = 0, facing +z).
struct CalibrationTargetMeshes {
  TriangleMesh paper;  // paper squares and the border
  TriangleMesh ink;    // ink squares
};
CalibrationTargetMeshes MakeCalibrationTargetMeshes(const CalibrationTargetSpec& spec);

// Adds the materials "calibration_paper" and "calibration_ink" (fixed temperatures, class
// kCalibrationTarget) and the target as the last actor of `world` (kind kProp, parts "paper"
// and "ink", the next free actor instance id). Returns the actor's index. The caller places it
// with PoseCalibrationTarget in every WorldPose it hands to a renderer.
int AddCalibrationTarget(const CalibrationTargetSpec& spec, World* world);

// Sets the pose of the target actor `actor` (both parts rigid with T) to X_WT in `pose`, growing
// pose->X_WP and pose->X_WA to hold it when the pose was made for the world without the target.
void PoseCalibrationTarget(int actor, const core::Transform& X_WT, WorldPose* pose);

}  // namespace tofir::scenes
