// Evaluating person detectors in 3D on dataset frames (`tofir eval-detector`,
// docs/range_detector.md): per depth camera (the ToF camera, the Kinect), the range detector with
// shape and with shape+IR features, each scored by its first layer and by the second layers
// train-range wrote, and the thermal ROI + depth fusion, on the test worlds of the datasets (the
// split of `tofir train-range`) or on every frame of datasets never trained on. Detections are
// matched to the people's box centres on the floor (eval/metrics/detection_pr.h), over all the
// people and per category (PersonCategory); REPORT/summary.json, pr_<variant>.csv, pr.svg,
// report.html with the paper's claims next to what this reproduces.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "eval/studies/range_data.h"

namespace tofir::eval {

struct RangeEvalOptions {
  std::vector<std::string> data_dirs;
  // range_*.yml.gz of tofir train-range (a ToF camera's in the folder, a Kinect's in
  // structured_light/: RangeSettings::ModelsFolder), mlp.yml.gz of tofir train.
  std::string models_dir;
  std::string out_dir;
  bool all_frames = false;  // every frame, not only the test worlds
  // The depth cameras to evaluate with; empty: every ToF camera and Kinect the first frame has.
  std::vector<std::string> depth_sensors;
  std::string thermal_sensor = "thermal";
  std::string calibration;  // a calibration.yaml whose believed section replaces the frames'
  bool progress = true;
};

// The people a score counts (PR curves over one category ignore everybody else: detections on
// them are neither found nor false). `reach_m`: how far the depth camera measures a person where
// they are (a ToF camera's unambiguous range, a Kinect's far limit). Every category but `all`
// takes only people whose box in the depth image the border does not cut and who stand within
// reach. "Whole" is a visible fraction (labels.json) of at least 0.8: the measure counts pixels
// that the person's projected triangles cover in part, so a person nothing hides scores
// 0.82-0.98 at 2-7 m from a 176 x 144 ToF camera.
//   all       every person of the labels;
//   easy      standing or walking, carrying nothing, whole;
//   tripod    standing or walking with a tripod, whole;
//   sitting   sitting, whole;
//   occluded  standing or walking, carrying nothing, 0.2-0.7 visible (clear of the bias above).
const std::vector<std::string>& PersonCategoryNames();
bool InPersonCategory(const std::string& category, const RangePersonTruth& person, double range_m,
                      double reach_m);

// Writes the report; returns summary.json's contents.
nlohmann::json EvalDetectors(const RangeEvalOptions& options);

}  // namespace tofir::eval
