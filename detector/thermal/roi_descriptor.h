// What the MLP and the SVM see of a ROI (model version 5, docs/detector.md): the 80 PCA
// components of the peak-divided 20 x 48 patch (pca_features.h) divided by their RMS over the
// training data, then the five region features of the Parzen window (ComputeRoiFeatures: mean,
// standard deviation, aspect ratio, entropy, fill) standardised by the training mean and
// standard deviation. Resampling to 20 x 48 throws the region's shape away: a wide warm surface
// and a standing person become patches of one size; the region features keep it.
#pragma once

#include <array>
#include <string>

#include <opencv2/core.hpp>

#include "detector/thermal/pca_features.h"

namespace tofir::detector {

class RoiDescriptor {
 public:
  static constexpr int kSize = PcaFeatures::kComponents + kRoiFeatureCount;

  // Fits the PCA, the components' RMS and the region features' mean and standard deviation.
  void Train(const LabelledRois& rois);
  // kSize floats.
  void Describe(const RoiSample& roi, float* out) const;
  // Rows of kSize (N x kSize, CV_32F).
  cv::Mat Describe(const std::vector<RoiSample>& rois) const;

  const PcaFeatures& pca() const { return pca_; }
  float component_scale() const { return component_scale_; }
  // Region feature d enters as (f_d - region_mean(d)) / region_std(d).
  double region_mean(int d) const { return region_mean_[d]; }
  double region_std(int d) const { return region_std_[d]; }

  // Keys pca_mean, pca_eigenvectors, pca_eigenvalues, feature_scale, region_mean, region_std.
  void Write(cv::FileStorage& fs) const;
  void Read(const cv::FileNode& model, const std::string& file);

 private:
  PcaFeatures pca_;
  float component_scale_ = 1;  // 1 / RMS of the training PCA components
  std::array<double, kRoiFeatureCount> region_mean_{}, region_std_{};
};

}  // namespace tofir::detector
