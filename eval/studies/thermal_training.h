// Training the four thermal ROI classifiers from dataset folders (`tofir train`): window
// segmentation of every thermal frame, ROIs labelled against ground truth (roi_labels.h), the
// split of thermal_data.h, then each classifier trained on the training frames with its
// hyper-parameters chosen on the validation frames. MODELS/<name>.yml.gz per classifier and
// MODELS/training.json (counts, split, each classifier's validation AUC).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "detector/thermal/thermal_classifier.h"
#include "detector/thermal/thermal_segmentation.h"
#include "eval/metrics/roi_labels.h"
#include "eval/studies/thermal_data.h"

namespace tofir::eval {

// Labelled ROIs of some frames.
struct RoiSet {
  detector::LabelledRois rois;          // label 1: single person
  std::vector<RoiCategory> categories;  // per ROI
  std::vector<int> frames;              // per ROI: index into the frame list
  int Count(RoiCategory c) const;
};

// Window-segments and labels the frames of `dirs` whose split is `which`.
RoiSet CollectRois(const std::vector<std::string>& dirs, const std::vector<Split>& split,
                   Split which, const detector::SegmentationConfig& config);

// The thermal frame folders (ListThermalFrames) of one or several dataset folders and their
// split, as one set (ReadDatasetSplit). `worlds`, when given, gets each frame's World().
void ReadSplit(const std::vector<std::string>& data_dirs, std::vector<std::string>* dirs,
               std::vector<Split>* split, std::vector<std::string>* worlds = nullptr);
inline void ReadSplit(const std::string& data_dir, std::vector<std::string>* dirs,
                      std::vector<Split>* split, std::vector<std::string>* worlds = nullptr) {
  ReadSplit(std::vector<std::string>{data_dir}, dirs, split, worlds);
}
// "a", or "a + b + c" for messages.
std::string JoinDataDirs(const std::vector<std::string>& data_dirs);

// Trains and writes the models; returns a one-paragraph summary for the console.
std::string TrainThermalModels(const std::vector<std::string>& data_dirs,
                               const std::string& models_dir, uint64_t seed);
inline std::string TrainThermalModels(const std::string& data_dir, const std::string& models_dir,
                                      uint64_t seed) {
  return TrainThermalModels(std::vector<std::string>{data_dir}, models_dir, seed);
}

// MODELS/<name>.yml.gz for every registered classifier, in ClassifierNames() order.
std::vector<std::unique_ptr<detector::ThermalClassifier>> LoadThermalModels(
    const std::string& models_dir);

}  // namespace tofir::eval
