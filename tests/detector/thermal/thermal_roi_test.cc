// What the classifiers see of a ROI: the Parzen window's five features against their closed
// form, and both they and the PCA inputs unchanged when the region's temperatures above the
// window's floor scale by a common factor (the level moves with the air and rock temperature);
// mirror images; the MLP's and the SVM's descriptor against cv::PCA and the features' own
// standardisation.
#include "detector/thermal/thermal_roi.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "detector/thermal/pca_features.h"
#include "detector/thermal/roi_descriptor.h"
#include "tests/detector/thermal/synthetic_thermal.h"

namespace tofir::detector {
namespace {

// A 4 x 2 box (rows x cols) whose region is six pixels: three at 0.2, three at 0.4.
RoiSample TwoLevelRoi(float scale) {
  RoiSample roi;
  roi.box = cv::Rect(0, 0, 2, 4);
  roi.patch = cv::Mat(4, 2, CV_32F, cv::Scalar(0.0f));
  roi.mask = cv::Mat(4, 2, CV_8U, cv::Scalar(0));
  const float values[6] = {0.2f, 0.2f, 0.2f, 0.4f, 0.4f, 0.4f};
  for (int i = 0; i < 6; ++i) {
    roi.patch.at<float>(i / 2, i % 2) = scale * values[i];
    roi.mask.at<uint8_t>(i / 2, i % 2) = 255;
  }
  roi.area_px = 6;
  return roi;
}

// Divided by the peak 0.4 the region holds 0.5 and 1 in equal parts: mean 0.75, standard
// deviation 0.25, one bit of entropy (histogram bins 8 and 15 of 16); aspect 4 / 2, fill 6 / 8.
TEST(RoiFeatures, MatchTheirClosedForm) {
  const RoiFeatures f = ComputeRoiFeatures(TwoLevelRoi(1.0f));
  EXPECT_NEAR(f[0], 0.75, 1e-6);
  EXPECT_NEAR(f[1], 0.25, 1e-6);
  EXPECT_DOUBLE_EQ(f[2], 2.0);
  EXPECT_NEAR(f[3], 1.0, 1e-12);
  EXPECT_DOUBLE_EQ(f[4], 0.75);
}

TEST(RoiFeatures, DoNotDependOnTheTemperatureLevel) {
  const RoiSample roi = TwoLevelRoi(1.0f), dimmer = TwoLevelRoi(0.6f);
  const RoiFeatures a = ComputeRoiFeatures(roi), b = ComputeRoiFeatures(dimmer);
  for (int d = 0; d < kRoiFeatureCount; ++d) EXPECT_NEAR(a[d], b[d], 1e-6) << d;

  std::vector<float> x(PcaFeatures::kInputs), y(PcaFeatures::kInputs), raw(PcaFeatures::kInputs);
  PcaFeatures::Input(roi, x.data());
  PcaFeatures::Input(dimmer, y.data());
  ResamplePatch(dimmer, PcaFeatures::kWidth, PcaFeatures::kHeight, raw.data());
  float peak = 0, raw_peak = 0;
  for (int i = 0; i < PcaFeatures::kInputs; ++i) {
    EXPECT_NEAR(x[i], y[i], 1e-6) << i;
    peak = std::max(peak, x[i]);
    raw_peak = std::max(raw_peak, raw[i]);
  }
  EXPECT_FLOAT_EQ(peak, 1.0f);
  EXPECT_NEAR(raw_peak, 0.24f, 1e-6);  // the window-scaled patch keeps the level
}

// A mirror image swaps left and right of patch and mask, twice gives the ROI back, and leaves
// the five region features alone (why the Parzen window trains without mirror copies).
TEST(MirrorImage, SwapsLeftAndRightAndKeepsTheRegionFeatures) {
  const RoiSample roi = TwoLevelRoi(1.0f);
  const RoiSample mirrored = MirrorImage(roi);
  for (int y = 0; y < roi.patch.rows; ++y) {
    for (int x = 0; x < roi.patch.cols; ++x) {
      EXPECT_EQ(mirrored.patch.at<float>(y, x), roi.patch.at<float>(y, roi.patch.cols - 1 - x));
      EXPECT_EQ(mirrored.mask.at<uint8_t>(y, x), roi.mask.at<uint8_t>(y, roi.mask.cols - 1 - x));
    }
  }
  EXPECT_EQ(cv::norm(MirrorImage(mirrored).patch, roi.patch, cv::NORM_INF), 0.0);
  EXPECT_EQ(ComputeRoiFeatures(mirrored), ComputeRoiFeatures(roi));
  EXPECT_EQ(mirrored.box, roi.box);
  EXPECT_EQ(mirrored.area_px, roi.area_px);
}

// The descriptor is cv::PCA::project of the peak-divided patch over the components' RMS, then the
// region features standardised to zero mean and unit variance over the training ROIs.
TEST(RoiDescriptor, IsThePcaProjectionThenTheStandardisedRegionFeatures) {
  const LabelledRois train = testing::SyntheticRois(21, 200);
  RoiDescriptor descriptor;
  descriptor.Train(train);
  const cv::Mat d = descriptor.Describe(train.rois);
  ASSERT_EQ(d.cols, PcaFeatures::kComponents + kRoiFeatureCount);
  const cv::Mat components = descriptor.pca().pca().project(PcaFeatures::Inputs(train.rois)) *
                             descriptor.component_scale();
  EXPECT_LT(cv::norm(d.colRange(0, PcaFeatures::kComponents), components, cv::NORM_INF), 1e-4);
  const cv::Mat c = d.colRange(0, PcaFeatures::kComponents);
  EXPECT_NEAR(cv::mean(c.mul(c))[0], 1.0, 1e-4);  // unit RMS
  for (int k = 0; k < kRoiFeatureCount; ++k) {
    const cv::Mat column = d.col(PcaFeatures::kComponents + k);
    cv::Scalar mean, stddev;
    cv::meanStdDev(column, mean, stddev);
    EXPECT_NEAR(mean[0], 0.0, 1e-5) << k;
    EXPECT_NEAR(stddev[0], 1.0, 1e-5) << k;
    const RoiFeatures f = ComputeRoiFeatures(train.rois[7]);
    EXPECT_NEAR(column.at<float>(7), (f[k] - descriptor.region_mean(k)) / descriptor.region_std(k),
                1e-5)
        << k;
  }
}

}  // namespace
}  // namespace tofir::detector
