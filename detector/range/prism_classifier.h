// The range detector's second layer (docs/range_detector.md, stage 5): a logistic regression
// over a prism's standardised features (prism_layer.h), paper or layered. Model files are
// cv::FileStorage YAML, format "tofir-range-prisms", version 1: feature_set ("paper" |
// "layered"), the scaler's mean and scale, the weights and the bias.
#pragma once

#include <string>

#include <Eigen/Core>

#include "detector/range/logistic_regression.h"
#include "detector/range/prism_layer.h"

namespace tofir::detector {

const char* PrismFeatureSetName(PrismFeatureSet set);  // "paper" | "layered"

struct PrismClassifier {
  PrismFeatureSet set = PrismFeatureSet::kLayered;
  FeatureScaler scaler;
  LogisticModel model;

  // P(person) of a prism's features: all layered ones (the paper set reads their first ten) or
  // exactly the set's.
  double Score(const Eigen::VectorXd& features) const;

  void Save(const std::string& path) const;
  // core::Error naming the file and the key for a missing, foreign or damaged file.
  static PrismClassifier Load(const std::string& path);
};

// X: prisms' layered features (rows), y: labels; trains on the columns of `set`.
PrismClassifier TrainPrismClassifier(const Eigen::MatrixXd& X, const Eigen::VectorXi& y,
                                     PrismFeatureSet set, const LogisticTraining& training);

}  // namespace tofir::detector
