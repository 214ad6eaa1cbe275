// PCA + MLP classifier (Dickens et al.): 80 PCA features (pca_features.h) into a perceptron
// 80-12-1 with sigmoid units, trained by back-propagation three times (different sample orders)
// keeping the weights with the smallest validation error (the mean of the two classes' mean
// squared errors). Training uses cv::ml::ANN_MLP with
// its symmetric sigmoid f(x) = beta (1 - e^-alpha x) / (1 + e^-alpha x), alpha = beta = 1.
//
// The PCA features enter the network divided by their RMS over the training data (one scale;
// ANN_MLP's per-input scaling is off, it would amplify the noise components).
//
// Scoring does not go through OpenCV: PCA projection, ANN_MLP's input scaling and the first
// layer are all linear, so they fold into one 12 x 960 matrix and a bias, evaluated with Eigen
// in float; then the 12 hidden sigmoids, the output unit and ANN_MLP's output scaling. The
// result equals cv::PCA::project + ANN_MLP::predict up to float rounding (a test checks 1e-5).
#pragma once

#include <Eigen/Core>
#include <opencv2/ml.hpp>

#include "detector/thermal/pca_features.h"

namespace tofir::detector {

class MlpClassifier : public ThermalClassifier {
 public:
  static constexpr int kHidden = 12;

  std::string Name() const override { return "mlp"; }
  void Train(const LabelledRois& train, const LabelledRois& validation, uint64_t seed) override;
  double Score(const RoiSample& roi) const override;
  double threshold() const override { return threshold_; }
  int OldestFormatVersion() const override { return kPeakNormalisedFeaturesVersion; }
  void Write(cv::FileStorage& fs) const override;
  void Read(const cv::FileNode& model, const std::string& file) override;

  // The fast path on a resampled patch (PcaFeatures::kInputs floats).
  float ScoreInput(const float* x) const;
  // The reference path: cv::PCA::project then ANN_MLP::predict, on inputs as rows
  // (N x kInputs, CV_32F); one score per row.
  std::vector<float> ScoreOpenCv(const cv::Mat& inputs) const;
  const PcaFeatures& features() const { return pca_; }
  const cv::Ptr<cv::ml::ANN_MLP>& network() const { return mlp_; }

 private:
  // Builds the folded forward pass from pca_ and mlp_ (checks the network's shape).
  void Fold(const std::string& file);

  PcaFeatures pca_;
  cv::Ptr<cv::ml::ANN_MLP> mlp_;
  // Folded forward pass.
  Eigen::Matrix<float, kHidden, Eigen::Dynamic, Eigen::RowMajor> hidden_weights_;  // 12 x 960
  Eigen::Matrix<float, kHidden, 1> hidden_bias_;
  Eigen::Matrix<float, kHidden, 1> output_weights_;
  float output_bias_ = 0;
  float feature_scale_ = 1;              // 1 / RMS of the training PCA features
  double threshold_ = 0;                 // decision threshold (Youden's J on validation)
  float alpha_ = 1, beta_ = 1;           // sigmoid parameters
  float out_scale_ = 1, out_shift_ = 0;  // ANN_MLP's output scaling
};

}  // namespace tofir::detector
