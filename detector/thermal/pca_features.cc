#include "detector/thermal/pca_features.h"

#include "core/error.h"

namespace tofir::detector {

void PcaFeatures::Input(const RoiSample& roi, float* x) {
  ResamplePeakNormalised(roi, kWidth, kHeight, x);
}

cv::Mat PcaFeatures::Inputs(const std::vector<RoiSample>& rois) {
  cv::Mat inputs(static_cast<int>(rois.size()), kInputs, CV_32F);
  for (int i = 0; i < inputs.rows; ++i) Input(rois[i], inputs.ptr<float>(i));
  return inputs;
}

void PcaFeatures::Train(const LabelledRois& rois) {
  if (rois.rois.size() < static_cast<std::size_t>(kComponents)) {
    throw core::Error("PCA features need at least " + std::to_string(kComponents) +
                      " training ROIs, got " + std::to_string(rois.rois.size()));
  }
  pca_ = cv::PCA(Inputs(rois.rois), cv::noArray(), cv::PCA::DATA_AS_ROW, kComponents);
  CacheEigen();
}

void PcaFeatures::CacheEigen() {
  TOFIR_CHECK(pca_.eigenvectors.rows == kComponents && pca_.eigenvectors.cols == kInputs);
  cv::Mat vectors, mean;
  pca_.eigenvectors.convertTo(vectors, CV_32F);
  pca_.mean.convertTo(mean, CV_32F);
  basis_.resize(kComponents, kInputs);
  mean_.resize(kInputs);
  for (int r = 0; r < kComponents; ++r) {
    for (int c = 0; c < kInputs; ++c) basis_(r, c) = vectors.at<float>(r, c);
  }
  for (int c = 0; c < kInputs; ++c) mean_(c) = mean.at<float>(0, c);
}

void PcaFeatures::Project(const float* x, float* y) const {
  Eigen::Map<const Eigen::VectorXf> in(x, kInputs);
  Eigen::Map<Eigen::VectorXf> out(y, kComponents);
  out.noalias() = basis_ * (in - mean_);
}

void PcaFeatures::Write(cv::FileStorage& fs) const {
  fs << "pca_mean" << pca_.mean << "pca_eigenvectors" << pca_.eigenvectors << "pca_eigenvalues"
     << pca_.eigenvalues;
}

void PcaFeatures::Read(const cv::FileNode& model, const std::string& file) {
  cv::Mat mean = ReadMatKey(model, "pca_mean", file, 1, kInputs);
  cv::Mat vectors = ReadMatKey(model, "pca_eigenvectors", file, kComponents, kInputs);
  cv::Mat values = ReadMatKey(model, "pca_eigenvalues", file, kComponents, 1);
  mean.convertTo(pca_.mean, CV_32F);
  vectors.convertTo(pca_.eigenvectors, CV_32F);
  values.convertTo(pca_.eigenvalues, CV_32F);
  CacheEigen();
}

}  // namespace tofir::detector
