#include "detector/thermal/template_classifier.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "detector/thermal/validation.h"

namespace tofir::detector {

void TemplateClassifier::Train(const LabelledRois& train, const LabelledRois& validation,
                               uint64_t /*seed: deterministic without one*/) {
  if (train.positives() == 0) throw core::Error("template: no people in the training data");
  std::array<double, kRows * kCols> sum{};
  int n = 0;
  for (std::size_t i = 0; i < train.rois.size(); ++i) {
    if (train.labels[i] == 0) continue;
    const Patch patch = PeakNormalisedPatch(train.rois[i]);
    for (std::size_t k = 0; k < patch.size(); ++k) sum[k] += patch[k];
    ++n;
  }
  for (std::size_t k = 0; k < sum.size(); ++k) template_[k] = static_cast<float>(sum[k] / n);
  std::vector<double> scores;
  for (const RoiSample& roi : validation.rois) scores.push_back(Score(roi));
  threshold_ = YoudenThreshold(scores, validation.labels);
}

TemplateClassifier::Patch TemplateClassifier::PeakNormalisedPatch(const RoiSample& roi) {
  Patch patch;
  ResamplePeakNormalised(roi, kCols, kRows, patch.data());
  return patch;
}

double TemplateClassifier::Score(const RoiSample& roi) const {
  const Patch patch = PeakNormalisedPatch(roi);
  float sad = 0;
  for (std::size_t k = 0; k < patch.size(); ++k) sad += std::abs(patch[k] - template_[k]);
  return -static_cast<double>(sad) / patch.size();
}

void TemplateClassifier::Write(cv::FileStorage& fs) const {
  cv::Mat t(kRows, kCols, CV_32F, const_cast<float*>(template_.data()));
  fs << "template" << t << "threshold" << threshold_;
}

void TemplateClassifier::Read(const cv::FileNode& model, const std::string& file) {
  const cv::Mat t = ReadMatKey(model, "template", file, kRows, kCols);
  for (int r = 0; r < kRows; ++r) {
    for (int c = 0; c < kCols; ++c)
      template_[r * kCols + c] = static_cast<float>(t.at<double>(r, c));
  }
  threshold_ = ReadRealKey(model, "threshold", file);
}

}  // namespace tofir::detector
