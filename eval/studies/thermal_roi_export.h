// The labelled ROIs that `tofir train` and `tofir eval-thermal` see, as one CSV table
// (`tofir export-rois`, docs/detector.md "ROI table"), so that other tools (NumPy, scikit-learn)
// can study or train on exactly what the classifiers get: per ROI its frame, world, split and
// ground-truth category, box, the Parzen features and the peak-divided 20 x 48 patch of the
// MLP and the SVM.
#pragma once

#include <string>
#include <vector>

namespace tofir::eval {

// Writes the table atomically to `csv_path`; returns the number of ROIs written.
int ExportThermalRois(const std::vector<std::string>& data_dirs, const std::string& csv_path);

}  // namespace tofir::eval
