// Refines the believed ToF -> thermal extrinsics by maximising the edge alignment score
// (edge_alignment.h) over a correction of the thermal camera's pose, with OpenCV's Nelder-Mead
// simplex (cv::DownhillSolver), coarse to fine: each level smooths the thermal edges less and
// starts from the level before (docs/calibration.md "Automatic ToF-thermal registration").
#pragma once

#include <array>
#include <functional>
#include <vector>

#include "core/camera_model.h"
#include "core/math.h"
#include "detector/registration/edge_alignment.h"

namespace tofir::detector {

// The parameters that move, in the order rotation x y z, translation x y z (the thermal camera's
// axes), so that the first ParameterCount() of them do: the rotation; the rotation and the
// translation across the optical axis; or all six. The translation along the optical axis only
// scales the image about its centre, and the rotation about it moves edges by r * angle, so with
// a narrow thermal field of view these two are the least constrained (docs/calibration.md).
enum class RefinedParameters { kRotation, kRotationAndLateral, kAll };
int ParameterCount(RefinedParameters parameters);
// "rotation", "rotation+xy", "all".
const char* ParameterName(RefinedParameters parameters);

struct ExtrinsicRefinementOptions {
  // Smoothing radius of each level, thermal pixels, coarse to fine.
  std::vector<double> radii_px = {16, 8, 4, 2};
  // The first level's simplex steps; each later level halves them.
  double rotation_step_deg = 1.0;
  double translation_step_m = 0.02;
  RefinedParameters parameters = RefinedParameters::kRotation;
  // The search stays within these of the believed extrinsics (a correction beyond them scores
  // below any inside): the believed calibration came from a calibration, and far from it the score
  // has spurious maxima (all edges pulled into the densest part of the thermal image).
  double max_rotation_deg = 5.0;
  double max_translation_m = 0.1;
  int restarts = 2;  // simplex runs per level, each from the best so far
  int max_iterations = 1500;
  int threads = 1;
};

// The correction Delta, expressed in the thermal camera frame: the refined thermal pose on the
// rig is X_RS_thermal * Delta, so the refined X_TC is Delta^-1 * X_TC.
struct ExtrinsicCorrection {
  core::Vec3 rotation_deg = core::Vec3::Zero();  // rotation vector, degrees
  core::Vec3 translation_m = core::Vec3::Zero();
  core::Transform Delta() const;
};

struct RefinementLevel {
  double radius_px = 0;
  double score_before = 0, score_after = 0;  // at this level's smoothing
  int evaluations = 0;
};

struct ExtrinsicRefinement {
  ExtrinsicCorrection correction;
  core::Transform X_TC = core::Transform::Identity();  // refined
  // At the finest level's smoothing.
  double score_before = 0, score_after = 0;
  // False when the finest level scored the refined extrinsics no higher than the believed ones;
  // the correction is then zero.
  bool improved = false;
  std::vector<RefinementLevel> levels;
  // How sharply the finest score falls when each parameter (rotation x y z about the thermal
  // camera's axes, then translation x y z along them) moves away from the optimum by
  // kSensitivityStep: score - mean(score(+step), score(-step)). Near 0: the data do not
  // constrain that parameter.
  std::array<double, 6> sensitivity{};
};

// Sensitivity steps: 0.25 degree, 1 cm.
inline constexpr double kSensitivityRotationDeg = 0.25;
inline constexpr double kSensitivityTranslationM = 0.01;

// X_TC_believed: ToF camera -> thermal camera of the believed calibration. `on_level`, when
// given, hears each level as it finishes (progress).
ExtrinsicRefinement RefineExtrinsics(
    const std::vector<RegistrationFrame>& frames, const core::CameraIntrinsics& thermal,
    const core::Transform& X_TC_believed, const ExtrinsicRefinementOptions& options,
    const std::function<void(const RefinementLevel&)>& on_level = {});

}  // namespace tofir::detector
