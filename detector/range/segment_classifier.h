// The range detector's segment classifier (docs/range_detector.md): one L2 logistic regression
// per elevation band, as the Stanford detector trains "separate classifiers for different
// elevations" (lumpy shapes near the roof are lamps more often than people). A segment's band
// is the height above the floor of its points' centroid, in the vehicle frame through the
// rig's mounting and the believed calibration. Band edges are ascending heights (m); n edges
// make n + 1 bands. Each band standardises its features (FeatureScaler) before the regression.
//
// Model files are cv::FileStorage YAML (".yml.gz" compressed), format "tofir-range-classifier",
// version 1: feature_set ("shape" | "shape+ir"), flying_pixel_max_z_variance_m2 (the threshold
// its segments were cut with, which the detector must use too), band_edges_m, and per band its
// scaler's mean and scale, the weights and the bias.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "detector/range/flying_pixels.h"
#include "detector/range/logistic_regression.h"
#include "detector/range/segment_features.h"

namespace tofir::detector {

const char* RangeFeatureSetName(RangeFeatureSet set);  // "shape" | "shape+ir"
// core::Error listing the names for an unknown one.
RangeFeatureSet ParseRangeFeatureSet(const std::string& name);

struct LabelledSegment {
  Eigen::VectorXd features;
  double height_m = 0;  // of the centroid above the floor
  int label = 0;        // 1: a person's cross-section
};

class SegmentClassifier {
 public:
  struct Band {
    FeatureScaler scaler;
    LogisticModel model;
  };

  SegmentClassifier() = default;
  SegmentClassifier(RangeFeatureSet set, std::vector<double> band_edges_m, std::vector<Band> bands);

  RangeFeatureSet feature_set() const { return set_; }
  const std::vector<double>& band_edges_m() const { return edges_; }
  int band_count() const { return static_cast<int>(bands_.size()); }
  const Band& band(int b) const { return bands_.at(static_cast<std::size_t>(b)); }
  // The flying-pixel threshold of the training segments (flying_pixels.h).
  double flying_pixel_max_z_variance_m2() const { return flying_m2_; }
  void set_flying_pixel_max_z_variance_m2(double m2) { flying_m2_ = m2; }
  // The band of a height: the number of edges at or below it.
  int BandOf(double height_m) const;
  // P(person | segment).
  double Probability(const Eigen::VectorXd& features, double height_m) const;

  void Save(const std::string& path) const;
  // core::Error naming the file and the key for a missing, foreign or damaged file.
  static SegmentClassifier Load(const std::string& path);

 private:
  RangeFeatureSet set_ = RangeFeatureSet::kShape;
  std::vector<double> edges_;
  std::vector<Band> bands_;
  double flying_m2_ = FlyingPixelConfig{}.max_z_variance_m2;
};

// Trains one regression per band on its segments. A band whose segments are all of one class
// (or that has none) gets the constant model of its smoothed class prior, bias
// log((positives + 1) / (negatives + 1)).
SegmentClassifier TrainSegmentClassifier(const std::vector<LabelledSegment>& segments,
                                         RangeFeatureSet set,
                                         const std::vector<double>& band_edges_m,
                                         const LogisticTraining& training);

}  // namespace tofir::detector
