// The PCA features shared by the MLP and SVM classifiers (Dickens et al.): the ROI patch
// resampled to 20 x 48 (width x height, 960 values) and projected onto the first 80 principal
// components of the training patches. Training uses cv::PCA; projection has a fast Eigen path
// equal to cv::PCA::project up to float rounding.
#pragma once

#include <string>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "detector/thermal/thermal_classifier.h"

namespace tofir::detector {

class PcaFeatures {
 public:
  static constexpr int kWidth = 20, kHeight = 48, kInputs = kWidth * kHeight;
  static constexpr int kComponents = 80;

  // Fits the components on the patches of `rois` (needs at least kComponents of them).
  void Train(const LabelledRois& rois);
  // The resampled, peak-divided patch (kInputs floats) of a ROI (ResamplePeakNormalised).
  static void Input(const RoiSample& roi, float* x);
  // Inputs of many ROIs as rows (N x kInputs, CV_32F).
  static cv::Mat Inputs(const std::vector<RoiSample>& rois);

  const cv::PCA& pca() const { return pca_; }
  // Row-major eigenvectors (kComponents x kInputs) and mean (kInputs), float.
  const Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>& basis() const {
    return basis_;
  }
  const Eigen::VectorXf& mean() const { return mean_; }
  // y = E (x - mean): kComponents floats.
  void Project(const float* x, float* y) const;

  void Write(cv::FileStorage& fs) const;  // keys pca_mean, pca_eigenvectors, pca_eigenvalues
  void Read(const cv::FileNode& model, const std::string& file);

 private:
  void CacheEigen();

  cv::PCA pca_;
  Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> basis_;
  Eigen::VectorXf mean_;
};

}  // namespace tofir::detector
