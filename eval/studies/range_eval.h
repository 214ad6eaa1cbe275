// Evaluating person detectors in 3D on dataset frames (`tofir eval-detector`,
// docs/range_detector.md): the range detector with shape and with shape+IR features, each scored
// by its first layer and by the second layers train-range wrote, and the thermal ROI + depth
// fusion, on the test worlds of the datasets (the split of `tofir train-range`) or on every frame
// of datasets never trained on. Detections are matched to the people's box centres on the floor
// (eval/metrics/detection_pr.h); REPORT/summary.json, pr_<variant>.csv, pr.svg, report.html.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace tofir::eval {

struct RangeEvalOptions {
  std::vector<std::string> data_dirs;
  std::string models_dir;  // range_*.yml.gz of tofir train-range, mlp.yml.gz of tofir train
  std::string out_dir;
  bool all_frames = false;  // every frame, not only the test worlds
  std::string tof_sensor = "tof", thermal_sensor = "thermal";
  bool progress = true;
};

// Writes the report; returns summary.json's contents.
nlohmann::json EvalDetectors(const RangeEvalOptions& options);

}  // namespace tofir::eval
