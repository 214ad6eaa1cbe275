// Segmentation on analytic thermal frames (Dickens et al. section III-A).
#include "detector/thermal/thermal_segmentation.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "core/error.h"
#include "tests/detector/thermal/synthetic_thermal.h"

namespace tofir::detector {
namespace {

using testing::FillRect;
using testing::RockFrame;

// Two people at 34 C (body and head rectangles, each at least the 3 px of the opening kernel so
// the opening leaves them exactly) on 25 C rock with 50 mK noise (the A300's NETD): noise is
// 36 sigma below the 26.8 C window, so nothing else survives.
cv::Mat TwoPeople(cv::Mat image) {
  FillRect(&image, 60, 80, 20, 80, 34.0);   // near person: body
  FillRect(&image, 65, 66, 10, 14, 34.0);   //              head
  FillRect(&image, 200, 110, 8, 30, 34.0);  // far person: body
  FillRect(&image, 202, 105, 4, 5, 34.0);   //             head
  return image;
}

TEST(ThermalSegmentation, WindowFindsExactlyTheTwoPeople) {
  const cv::Mat image = TwoPeople(RockFrame(320, 240, 25.0, 0.05, 1));
  SegmentationConfig config;
  const std::vector<Roi> rois = Segment(MakeIntensity(image, false, config), config);
  ASSERT_EQ(rois.size(), 2u);
  EXPECT_EQ(rois[0].box, cv::Rect(60, 66, 20, 94));  // head and body
  EXPECT_EQ(rois[1].box, cv::Rect(200, 105, 8, 35));
  EXPECT_EQ(rois[0].area_px, 20 * 80 + 10 * 14);
  EXPECT_EQ(rois[1].area_px, 8 * 30 + 4 * 5);
}

TEST(ThermalSegmentation, OpeningRemovesSpecklesButKeepsPeople) {
  cv::Mat image = TwoPeople(RockFrame(320, 240, 25.0, 0.05, 2));
  // Hot pixels and 2 px specks inside the window: noise regions the opening must remove.
  for (int i = 0; i < 30; ++i) FillRect(&image, 10 + 9 * i, 20 + (i % 5) * 7, 1 + i % 2, 2, 30.0);
  SegmentationConfig config;
  EXPECT_EQ(Segment(MakeIntensity(image, false, config), config).size(), 2u);
  config.opening_px = 0;
  config.min_area_px = 1;
  EXPECT_EQ(Segment(MakeIntensity(image, false, config), config).size(), 32u);
}

// The paper: "Otsu's threshold selection does not work on the thermal images ... the temperature
// distribution is unimodal due to the uniformity of the background temperature". On rock that
// warms from 21 C at the floor to 28 C at the roof, the people are 2.6 % of the pixels; the
// between-class variance is largest when the split cuts the background mode itself, so half of
// the rock becomes one huge region and the people are merged into it or lost.
TEST(ThermalSegmentation, OtsuFailsOnAUnimodalBackground) {
  cv::Mat image = RockFrame(320, 240, 0.0, 0.05, 3);
  for (int y = 0; y < image.rows; ++y) image.row(y) += 28.0 - 7.0 * y / (image.rows - 1);
  image = TwoPeople(image);
  SegmentationConfig config;
  config.method = SegmentationMethod::kOtsu;
  const std::vector<Roi> otsu = Segment(MakeIntensity(image, false, config), config);
  ASSERT_FALSE(otsu.empty());
  int largest = 0;
  for (const Roi& roi : otsu) largest = std::max(largest, roi.area_px);
  EXPECT_GT(largest, image.rows * image.cols / 4);
  // Neither person comes out as its own region.
  for (const Roi& roi : otsu) {
    EXPECT_NE(roi.box, cv::Rect(60, 66, 20, 94));
    EXPECT_NE(roi.box, cv::Rect(200, 105, 8, 35));
  }
  // The window on the same frame still gives the two people (the rock stays below 26.8 C in its
  // lower 83 %, and the warm roof band is one wide region, not a person-shaped one).
  config.method = SegmentationMethod::kWindow;
  const std::vector<Roi> window = Segment(MakeIntensity(image, false, config), config);
  EXPECT_TRUE(std::any_of(window.begin(), window.end(),
                          [](const Roi& r) { return r.box == cv::Rect(60, 66, 20, 94); }));
}

TEST(ThermalSegmentation, OtsuWorksWhenTheHistogramIsBimodal) {
  // Half the frame warm: two clear modes, the case Otsu's method assumes.
  cv::Mat image = RockFrame(320, 240, 25.0, 0.05, 4);
  FillRect(&image, 0, 0, 160, 240, 34.0);
  SegmentationConfig config;
  config.method = SegmentationMethod::kOtsu;
  const std::vector<Roi> rois = Segment(MakeIntensity(image, false, config), config);
  ASSERT_EQ(rois.size(), 1u);
  EXPECT_EQ(rois[0].box, cv::Rect(0, 0, 160, 240));
}

TEST(ThermalSegmentation, EdgeSegmentationSplitsPeopleAlongClothingEdges) {
  // A near person with a 34 C head and 30 C clothes: Canny finds the skin/cloth edge across the
  // body, so edge + intensity regions break the person in pieces (the paper's observation).
  cv::Mat image = RockFrame(320, 240, 25.0, 0.05, 5);
  testing::DrawPerson(&image, 120, 220, 180, 34.0, 30.0);
  SegmentationConfig config;
  config.method = SegmentationMethod::kEdge;
  EXPECT_GE(Segment(MakeIntensity(image, false, config), config).size(), 2u);
  config.method = SegmentationMethod::kWindow;
  EXPECT_EQ(Segment(MakeIntensity(image, false, config), config).size(), 1u);
}

TEST(ThermalSegmentation, RelativeFramesGetAnAdaptiveWindow) {
  // The same two people in AGC counts (no absolute scale): counts = 7000 + 400 * (T - 25 C).
  cv::Mat image = TwoPeople(RockFrame(320, 240, 25.0, 0.05, 6));
  cv::Mat counts = image * 400.0 - 25.0 * 400.0 + 7000.0;
  SegmentationConfig config;
  const ThermalIntensity intensity = MakeIntensity(counts, true, config);
  EXPECT_GT(intensity.lo, 7000 + 400 * 0.3);  // far above the background's noise
  EXPECT_LT(intensity.lo, 7000 + 400 * 9.0);  // below the people
  const std::vector<Roi> rois = Segment(intensity, config);
  ASSERT_EQ(rois.size(), 2u);
  EXPECT_EQ(rois[0].box, cv::Rect(60, 66, 20, 94));
  EXPECT_EQ(rois[1].box, cv::Rect(200, 105, 8, 35));
}

TEST(ThermalSegmentation, RelativeWindowIgnoresASmoothlyVaryingBackground) {
  // Rock from 21 C (left) to 27 C (right), as in a drift with warm and cool walls: the image's
  // robust spread is 2.2 K, and a window starting six of it above the median would miss the
  // people at 34 C. Six times the pixel noise (50 mK) and 35 % of the way to the warm tail do not.
  cv::Mat image = RockFrame(320, 240, 0.0, 0.05, 7);
  for (int x = 0; x < image.cols; ++x) image.col(x) += 21.0 + 6.0 * x / (image.cols - 1);
  image = TwoPeople(image);
  cv::Mat counts = image * 400.0 - 25.0 * 400.0 + 7000.0;
  SegmentationConfig config;
  const ThermalIntensity intensity = MakeIntensity(counts, true, config);
  EXPECT_GT(intensity.lo, 7000 + 400 * 2.0);  // above the warmest rock (27 C)
  EXPECT_LT(intensity.lo, 7000 + 400 * 9.0);  // below the people
  const std::vector<Roi> rois = Segment(intensity, config);
  ASSERT_EQ(rois.size(), 2u);
  EXPECT_EQ(rois[0].box, cv::Rect(60, 66, 20, 94));
  EXPECT_EQ(rois[1].box, cv::Rect(200, 105, 8, 35));
}

TEST(ThermalSegmentation, NanPixelsAreBackgroundAndConfigIsValidated) {
  cv::Mat image = TwoPeople(RockFrame(320, 240, 25.0, 0.05, 7));
  image(cv::Rect(60, 80, 20, 10)).setTo(std::numeric_limits<float>::quiet_NaN());
  SegmentationConfig config;
  const std::vector<Roi> rois = Segment(MakeIntensity(image, false, config), config);
  ASSERT_EQ(rois.size(), 3u);  // the NaN band cuts the head off the near person's body
  config.window_min_C = 40;
  EXPECT_THROW(config.Validate(), core::Error);
  EXPECT_THROW(ParseSegmentationMethod("watershed"), core::Error);
}

}  // namespace
}  // namespace tofir::detector
