// The range detector end to end on ray-cast frames of an analytic scene: a floor, a wall 12 m
// ahead and a person-sized upright cylinder (radius 0.2 m, 1.75 m tall). The segment
// classifier is trained on frames with the cylinder at six places and tested at a seventh: the
// one detection lies on the cylinder; a frame with no cylinder gives none.
#include "detector/range/range_detector.h"

#include <gtest/gtest.h>

#include <optional>

#include "tests/detector/range/analytic_range_scene.h"

namespace tofir::detector {
namespace {

using testing::Camera;
using testing::kRadius_m;
using testing::Mounting;
using testing::Render;

TEST(RangeDetector, FindsTheCylinderItWasNotTrainedOn) {
  const RangeDetectorConfig config;
  const SegmentClassifier classifier = testing::TrainOnCylinders(config.segments);
  const RangeDetector detector(config, classifier, std::nullopt, Camera(), std::nullopt,
                               Mounting());

  const Eigen::Vector2d truth(6.5, -0.4);
  const std::vector<Detection> found = detector.Detect(Render(truth).points_C, 1.0, nullptr);
  ASSERT_EQ(found.size(), 1u);
  const core::Vec3 ground = Mounting() * found[0].position_R;
  // The visible centre: the cylinder's front, within its radius of the axis.
  EXPECT_LT((ground.head<2>() - truth).norm(), kRadius_m + 0.1) << ground.transpose();
  EXPECT_EQ(found[0].sources, std::vector<std::string>{"tof"});
  EXPECT_TRUE(detector.Detect(Render(std::nullopt).points_C, 1.0, nullptr).empty());
}

// Detect reuses one result's buffers from frame to frame: frames with and without the cylinder
// in turn give what a fresh Run gives each, bit for bit.
TEST(RangeDetector, ReusedBuffersChangeNothing) {
  const RangeDetectorConfig config;
  const RangeDetector detector(config, testing::TrainOnCylinders(config.segments), std::nullopt,
                               Camera(), std::nullopt, Mounting());
  const core::ImageF with = Render(Eigen::Vector2d(5, 0.3)).points_C;
  const core::ImageF without = Render(std::nullopt).points_C;
  for (const core::ImageF* frame : {&with, &without, &with, &with}) {
    const std::vector<Detection> fresh = detector.Run(*frame, 1.0, nullptr).detections;
    const std::vector<Detection> reused = detector.Detect(*frame, 1.0, nullptr);
    ASSERT_EQ(reused.size(), fresh.size());
    for (std::size_t k = 0; k < fresh.size(); ++k) {
      EXPECT_EQ(reused[k].position_R, fresh[k].position_R);
      EXPECT_EQ(reused[k].covariance_R, fresh[k].covariance_R);
      EXPECT_EQ(reused[k].score, fresh[k].score);
    }
  }
}

}  // namespace
}  // namespace tofir::detector
