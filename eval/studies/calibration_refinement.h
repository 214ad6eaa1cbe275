// `tofir refine-calibration`: refines a dataset's believed ToF -> thermal extrinsics from its
// measurements alone (docs/calibration.md "Automatic ToF-thermal registration"). Reads each
// frame's <tof>_depth_mm.png (points through the believed ToF intrinsics), <tof>_confidence.png
// and <tof>_amplitude.png when present, the thermal image (<thermal>_cK.png or _counts.png) and
// calibration.yaml's believed section; the edge alignment of detector/registration/ does the
// rest. The `true` section is read only to be copied to the output and to report, beside the
// result, how far the believed and the refined calibrations are from it.
#pragma once

#include <string>

#include <nlohmann/json_fwd.hpp>

#include "core/calibration.h"
#include "detector/registration/extrinsic_refinement.h"
#include "detector/registration/tof_edges.h"

namespace tofir::eval {

struct CalibrationRefinementOptions {
  std::string data_dir;  // a dataset folder (frames/NNNNNN) or one frame folder
  std::string tof_sensor = "tof";
  std::string thermal_sensor = "thermal";
  int max_frames = 0;  // > 0: at most this many frames, evenly spaced over the dataset
  bool progress = true;
  detector::ToFEdgeOptions edges;
  detector::ExtrinsicRefinementOptions refinement;
};

struct CalibrationRefinement {
  core::RigCalibration truth;     // the frames' `true` section
  core::RigCalibration believed;  // their `believed` section
  core::RigCalibration refined;   // believed, with the thermal camera's pose refined
  detector::ExtrinsicRefinement result;
  int frames_listed = 0, frames_used = 0;
  int64_t edge_points = 0;
  double score_true = 0;  // the objective (finest level) of the true extrinsics: evaluation only
};

// core::Error naming the folder or file: no frames, a frame whose sensors are missing or whose
// images do not match the calibration, frames with different believed calibrations, or no edge
// to align.
CalibrationRefinement RefineCalibration(const CalibrationRefinementOptions& options);

// The JSON summary `tofir refine-calibration` prints: frames used, the objective before and
// after (per level), the correction, the sensitivity per parameter and, from the `true` section,
// the errors of the believed and the refined extrinsics.
nlohmann::json RefinementSummary(const CalibrationRefinement& refinement,
                                 const CalibrationRefinementOptions& options);

// The thermal camera's pose error relative to the ToF camera, estimate against truth: the
// position error (m, in the thermal camera's axes of the truth) and the rotation angle (deg).
struct ExtrinsicError {
  core::Vec3 translation_m = core::Vec3::Zero();
  double rotation_deg = 0;
};
ExtrinsicError ExtrinsicErrorOf(const core::RigCalibration& estimate,
                                const core::RigCalibration& truth, const std::string& tof_sensor,
                                const std::string& thermal_sensor);

}  // namespace tofir::eval
