// Training the range detector from dataset folders (`tofir train-range`, docs/range_detector.md):
// the frames of range_data.h split by world (train / validation / test), then
//   1. the flying-pixel threshold: the candidate whose shape-only segment classifier, trained on
//      the training frames, ranks the validation frames' segments best (ROC AUC);
//   2. per feature set (shape, shape+ir) the banded segment classifier on the training frames,
//      scored on the test frames' segments (ROC AUC), next to an RBF SVM (OpenCV) and a logistic
//      regression trained on the same subsample (the paper's "logistic ~ RBF SVM"), the SVM's C
//      and gamma chosen on the validation frames' segments;
//   3. the second layer (paper and layered prism features) trained on the validation frames'
//      prisms, as the paper trained its two layers on separate frames, and scored on the test
//      frames' prisms against the first layer's mean probability.
// A segment is a person's when at least half its pixels show a person (gt/<tof>_instance.png); a
// prism is positive when a person's box centre lies within kMatchRadius_m of its centre on the
// floor. Heights and floor positions use the rig's pose over the floor (SplitRangeFrame::X_FR).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "detector/range/logistic_regression.h"
#include "detector/range/range_detector.h"
#include "eval/studies/range_data.h"

namespace tofir::eval {

constexpr double kMatchRadius_m = 0.5;

struct RangeTrainingOptions {
  std::vector<std::string> data_dirs;
  std::string models_dir;
  std::string tof_sensor = "tof", thermal_sensor = "thermal";
  std::vector<double> band_edges_m = {0.5, 1.0, 1.5};
  // (1.6 cm)², (3.2 cm)², (5 cm)², (10 cm)², (20 cm)².
  std::vector<double> flying_pixel_candidates_m2 = {0.00025, 0.001, 0.0025, 0.01, 0.04};
  detector::LogisticTraining logistic;
  detector::RangeDetectorConfig detector;
  int svm_subsample = 3000;  // segments each of the SVM and its matched logistic train on
  uint64_t seed = 1;
  bool progress = true;
};

// The labelled segments of one frame (features of `set`, height of the centroid over the floor):
// a segment is a person's when at least half its pixels show one.
std::vector<detector::LabelledSegment> LabelSegments(const SplitRangeFrame& frame,
                                                     detector::RangeFeatureSet set,
                                                     const detector::FlyingPixelConfig& flying,
                                                     const detector::ScanSegmentConfig& cuts);

// Trains, writes MODELS/range_shape.yml.gz, MODELS/range_shape_ir.yml.gz (when every frame has
// the thermal camera), their second layers MODELS/range_prisms_<paper|layered>_<shape|shape_ir>
// .yml.gz and MODELS/range_training.json; returns that JSON (counts, split, the chosen
// threshold, every score above).
nlohmann::json TrainRangeDetector(const RangeTrainingOptions& options);

}  // namespace tofir::eval
