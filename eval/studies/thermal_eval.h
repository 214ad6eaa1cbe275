// Evaluation of the thermal ROI detector (`tofir eval-thermal`, docs/detector.md) on the
// held-out test frames of a dataset (thermal_data.h split), or on all of its frames: per classifier
// ROC (CSV, gnuplot SVG), AUC, TPR at FPR 1 % and 5 %, maximum TPR; classifier speed in
// classifications/s next to the paper's MATLAB figures; the segmentation comparison (window, Otsu,
// edge + intensity; ROIs per person and spurious ROIs, tunnel and office); a stress table of the
// full pipeline's recall (rock temperature towards the window, falling air temperature, thickening
// mist) on freshly rendered scenes; report.html with everything embedded. Also the detector page of
// `make demo`.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tofir::eval {

struct ThermalEvalOptions {
  std::vector<std::string> data_dirs;  // one or several dataset folders, split together
  std::string models_dir;
  std::string out_dir;
  int stress_frames = 3;    // rendered frames per stress level (0: no stress table)
  bool all_frames = false;  // every frame is a test frame (a dataset never trained on)
  int threads = 0;          // rendering threads for the stress scenes
};

// Returns a short summary for the console. core::Error for bad inputs.
std::string EvalThermal(const ThermalEvalOptions& options);

// `make demo`'s detector page: window segmentation + every classifier on the thermal frames of
// out_dir/frames/*, decisions by the MLP; out_dir/report.html with each frame (ROIs drawn:
// green person, red not), a detections table and the ROI labels from ground truth. Returns the
// report's path, or "" when the frames have no thermal images; core::Error without models.
std::string WriteThermalDemoReport(const std::string& out_dir, const std::string& models_dir);

}  // namespace tofir::eval
