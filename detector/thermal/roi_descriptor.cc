#include "detector/thermal/roi_descriptor.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace tofir::detector {

void RoiDescriptor::Train(const LabelledRois& rois) {
  pca_.Train(rois);
  const cv::Mat components = pca_.pca().project(PcaFeatures::Inputs(rois.rois));
  component_scale_ =
      static_cast<float>(1.0 / std::sqrt(std::max(1e-12, cv::mean(components.mul(components))[0])));
  std::array<double, kRoiFeatureCount> sum{}, sum2{};
  for (const RoiSample& roi : rois.rois) {
    const RoiFeatures f = ComputeRoiFeatures(roi);
    for (int d = 0; d < kRoiFeatureCount; ++d) {
      sum[d] += f[d];
      sum2[d] += f[d] * f[d];
    }
  }
  const double n = static_cast<double>(rois.rois.size());
  for (int d = 0; d < kRoiFeatureCount; ++d) {
    region_mean_[d] = sum[d] / n;
    // A constant feature carries nothing: a unit scale keeps it finite.
    const double variance = sum2[d] / n - region_mean_[d] * region_mean_[d];
    region_std_[d] = variance > 1e-12 ? std::sqrt(variance) : 1.0;
  }
}

void RoiDescriptor::Describe(const RoiSample& roi, float* out) const {
  float x[PcaFeatures::kInputs];
  PcaFeatures::Input(roi, x);
  pca_.Project(x, out);
  for (int i = 0; i < PcaFeatures::kComponents; ++i) out[i] *= component_scale_;
  const RoiFeatures f = ComputeRoiFeatures(roi);
  for (int d = 0; d < kRoiFeatureCount; ++d) {
    out[PcaFeatures::kComponents + d] =
        static_cast<float>((f[d] - region_mean_[d]) / region_std_[d]);
  }
}

cv::Mat RoiDescriptor::Describe(const std::vector<RoiSample>& rois) const {
  cv::Mat out(static_cast<int>(rois.size()), kSize, CV_32F);
  for (int i = 0; i < out.rows; ++i) Describe(rois[i], out.ptr<float>(i));
  return out;
}

void RoiDescriptor::Write(cv::FileStorage& fs) const {
  pca_.Write(fs);
  fs << "feature_scale" << component_scale_;
  fs << "region_mean"
     << cv::Mat(1, kRoiFeatureCount, CV_64F, const_cast<double*>(region_mean_.data()));
  fs << "region_std"
     << cv::Mat(1, kRoiFeatureCount, CV_64F, const_cast<double*>(region_std_.data()));
}

void RoiDescriptor::Read(const cv::FileNode& model, const std::string& file) {
  pca_.Read(model, file);
  component_scale_ = static_cast<float>(ReadRealKey(model, "feature_scale", file));
  if (!(component_scale_ > 0)) throw core::Error(file + ": key 'model.feature_scale' must be > 0");
  const cv::Mat mean = ReadMatKey(model, "region_mean", file, 1, kRoiFeatureCount);
  const cv::Mat std = ReadMatKey(model, "region_std", file, 1, kRoiFeatureCount);
  for (int d = 0; d < kRoiFeatureCount; ++d) {
    region_mean_[d] = mean.at<double>(d);
    region_std_[d] = std.at<double>(d);
    if (!std::isfinite(region_mean_[d])) {
      throw core::Error(file + ": key 'model.region_mean' must be finite");
    }
    if (!(region_std_[d] > 0) || !std::isfinite(region_std_[d])) {
      throw core::Error(file + ": key 'model.region_std' must be finite and > 0");
    }
  }
}

}  // namespace tofir::detector
