// PCA + MLP classifier (Dickens et al.): the 85 features of roi_descriptor.h (80 PCA components,
// five region features) into a perceptron 85-12-1 with sigmoid units, trained by back-propagation
// three times (different sample orders) keeping the weights with the smallest validation error (the
// mean of the two classes' mean squared errors). Training uses cv::ml::ANN_MLP with its symmetric
// sigmoid f(x) = beta (1 - e^-alpha x) / (1 + e^-alpha x), alpha = beta = 1.
//
// The PCA components enter the network divided by their RMS over the training data (one scale;
// ANN_MLP's per-input scaling is off, it would amplify the noise components).
//
// Scoring does not go through OpenCV: PCA projection, the region features' standardisation,
// ANN_MLP's input scaling and the first layer are all linear, so they fold into a 12 x 960
// matrix on the patch, a 12 x 5 one on the region features and a bias, evaluated with Eigen in
// float; then the 12 hidden sigmoids, the output unit and ANN_MLP's output scaling. The
// result equals cv::PCA::project + ANN_MLP::predict up to float rounding (a test checks 1e-5).
#pragma once

#include <Eigen/Core>
#include <opencv2/ml.hpp>

#include "detector/thermal/roi_descriptor.h"

namespace tofir::detector {

class MlpClassifier : public ThermalClassifier {
 public:
  static constexpr int kHidden = 12;

  std::string Name() const override { return "mlp"; }
  void Train(const LabelledRois& train, const LabelledRois& validation, uint64_t seed) override;
  double Score(const RoiSample& roi) const override;
  double threshold() const override { return threshold_; }
  int OldestFormatVersion() const override { return kRegionFeaturesVersion; }
  void Write(cv::FileStorage& fs) const override;
  void Read(const cv::FileNode& model, const std::string& file) override;

  // The fast path on a resampled, peak-divided patch (PcaFeatures::kInputs floats) and the
  // region's features.
  float ScoreInput(const float* x, const RoiFeatures& region) const;
  // The reference path: RoiDescriptor (cv::PCA::project) then ANN_MLP::predict; one score per
  // ROI.
  std::vector<float> ScoreOpenCv(const std::vector<RoiSample>& rois) const;
  const cv::Ptr<cv::ml::ANN_MLP>& network() const { return mlp_; }

 private:
  // Builds the folded forward pass from descriptor_ and mlp_ (checks the network's shape).
  void Fold(const std::string& file);

  RoiDescriptor descriptor_;
  cv::Ptr<cv::ml::ANN_MLP> mlp_;
  // Folded forward pass.
  Eigen::Matrix<float, kHidden, Eigen::Dynamic, Eigen::RowMajor> hidden_weights_;  // 12 x 960
  Eigen::Matrix<float, kHidden, kRoiFeatureCount> region_weights_;                 // 12 x 5
  Eigen::Matrix<float, kHidden, 1> hidden_bias_;
  Eigen::Matrix<float, kHidden, 1> output_weights_;
  float output_bias_ = 0;
  double threshold_ = 0;                 // decision threshold (Youden's J on validation)
  float alpha_ = 1, beta_ = 1;           // sigmoid parameters
  float out_scale_ = 1, out_shift_ = 0;  // ANN_MLP's output scaling
};

}  // namespace tofir::detector
