// PCA + RBF SVM classifier (Dickens et al., longer version): the 85 features of
// roi_descriptor.h (80 PCA components, five region features) into cv::ml::SVM (C_SVC, RBF
// kernel). C and gamma come from a grid, the pair with the largest validation AUC. The score is
// the decision function, signed so that people score high; the decision threshold maximises
// TPR - FPR on the validation data (the SVM's own boundary leans towards the common class).
#pragma once

#include <opencv2/ml.hpp>

#include "detector/thermal/roi_descriptor.h"

namespace tofir::detector {

class SvmClassifier : public ThermalClassifier {
 public:
  std::string Name() const override { return "svm"; }
  void Train(const LabelledRois& train, const LabelledRois& validation, uint64_t seed) override;
  double Score(const RoiSample& roi) const override;
  double threshold() const override { return threshold_; }
  int OldestFormatVersion() const override { return kRegionFeaturesVersion; }
  void Write(cv::FileStorage& fs) const override;
  void Read(const cv::FileNode& model, const std::string& file) override;

  double c() const { return svm_->getC(); }
  double gamma() const { return svm_->getGamma(); }
  int support_vectors() const { return svm_->getSupportVectors().rows; }

 private:
  RoiDescriptor descriptor_;
  float sign_ = 1;        // +1 or -1: makes people score high
  double threshold_ = 0;  // decision threshold (Youden's J on validation)
  cv::Ptr<cv::ml::SVM> svm_;
};

}  // namespace tofir::detector
