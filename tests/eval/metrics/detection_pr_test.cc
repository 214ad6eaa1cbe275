// Detection matching and scores by hand: two frames, five detections (a duplicate among them),
// three people; AP, the log-average miss rate and precision at a recall computed below.
#include "eval/metrics/detection_pr.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"

namespace tofir::eval {
namespace {

// Frame 1: people at (5, 0) (range 5) and (8, 1) (range 8.1); detections at 0.9 on the first
// (0.2 m off), 0.8 nowhere, 0.3 on the second (0.14 m). Frame 2: a person at (4, -1) (range
// 4.1); detections at 0.7 (0.4 m off) and 0.6 on the same person (a duplicate: false).
std::vector<FrameDetections> Frames() {
  FrameDetections a, b;
  a.people_m = {{5, 0}, {8, 1}};
  a.people_range_m = {5.0, 8.1};
  a.detections = {{{5.2, 0}, 0.9}, {{7, 3}, 0.8}, {{8.1, 1.1}, 0.3}};
  b.people_m = {{4, -1}};
  b.people_range_m = {4.1};
  b.detections = {{{4.2, -1}, 0.6}, {{4, -1.4}, 0.7}};
  return {a, b};
}

TEST(DetectionPr, MatchesByScoreAndRadius) {
  const DetectionCurve c = MatchDetections(Frames(), 0.5);
  EXPECT_EQ(c.people, 3);
  EXPECT_EQ(c.frames, 2);
  ASSERT_EQ(c.matches.size(), 5u);
  // By score: 0.9 TP, 0.8 FP, 0.7 TP (taken before the 0.6 on the same person), 0.6 FP, 0.3 TP.
  const bool tp[5] = {true, false, true, false, true};
  for (int i = 0; i < 5; ++i) EXPECT_EQ(c.matches[i].true_positive, tp[i]) << i;
  EXPECT_NEAR(c.matches[2].error_m, 0.4, 1e-12);
  EXPECT_NEAR(c.matches[2].range_m, 4.1, 1e-12);
  const double recall[5] = {1 / 3.0, 1 / 3.0, 2 / 3.0, 2 / 3.0, 1};
  const double precision[5] = {1, 0.5, 2 / 3.0, 0.5, 0.6};
  const double fppf[5] = {0, 0.5, 0.5, 1, 1};
  for (int i = 0; i < 5; ++i) {
    EXPECT_NEAR(c.recall[i], recall[i], 1e-12);
    EXPECT_NEAR(c.precision[i], precision[i], 1e-12);
    EXPECT_NEAR(c.fppf[i], fppf[i], 1e-12);
  }
  // A smaller radius loses the 0.4 m match: the 0.6 one (0.2 m) takes the person instead.
  const DetectionCurve tight = MatchDetections(Frames(), 0.3);
  EXPECT_FALSE(tight.matches[2].true_positive);
  EXPECT_TRUE(tight.matches[3].true_positive);
  EXPECT_THROW(MatchDetections(Frames(), 0.0), core::Error);
}

// AP: the precision envelope from the right is 1, 2/3, 2/3, 0.6, 0.6 over recall steps of 1/3 at
// points 0, 2 and 4: (1 + 2/3 + 0.6) / 3.
// Log-average miss rate: FPPF references 10^(-2 + k/4), k = 0..8; below 0.5 the last point with
// FPPF <= ref is the first detection (miss 2/3), at 0.562 the third (miss 1/3), at 1 the last
// (miss 0, counted as 1e-10): exp((7 ln(2/3) + ln(1/3) + ln(1e-10)) / 9).
TEST(DetectionPr, AveragePrecisionMissRateAndPrecisionAtRecall) {
  const DetectionCurve c = MatchDetections(Frames(), 0.5);
  EXPECT_NEAR(AveragePrecision(c), (1 + 2 / 3.0 + 0.6) / 3, 1e-12);
  EXPECT_NEAR(LogAverageMissRate(c),
              std::exp((7 * std::log(2 / 3.0) + std::log(1 / 3.0) + std::log(1e-10)) / 9), 1e-12);
  EXPECT_NEAR(PrecisionAtRecall(c, 0.6), 2 / 3.0, 1e-12);
  EXPECT_EQ(PrecisionAtRecall(c, 1.01), 0.0);
  EXPECT_TRUE(std::isnan(AveragePrecision(MatchDetections({}, 0.5))));
  EXPECT_TRUE(std::isnan(LogAverageMissRate(MatchDetections({}, 0.5))));
}

// Ignoring the second person of frame 1 (at (8, 1)): the 0.3 detection on them leaves the curve,
// the 0.8 one (2.2 m from them) stays false, and only two people count.
TEST(DetectionPr, IgnoredPeopleAreNeitherFoundNorMissed) {
  std::vector<FrameDetections> frames = Frames();
  frames[0].people_ignored = {false, true};
  const DetectionCurve c = MatchDetections(frames, 0.5);
  EXPECT_EQ(c.people, 2);
  ASSERT_EQ(c.matches.size(), 4u);
  const bool tp[4] = {true, false, true, false};  // 0.9, 0.8, 0.7, 0.6
  for (int i = 0; i < 4; ++i) EXPECT_EQ(c.matches[i].true_positive, tp[i]) << i;
  EXPECT_NEAR(c.recall.back(), 1.0, 1e-12);
  EXPECT_NEAR(c.precision.back(), 0.5, 1e-12);
  // A counted person is preferred to an ignored one at the same place.
  frames[1].people_m.push_back({4.2, -1});
  frames[1].people_range_m.push_back(4.3);
  frames[1].people_ignored = {false, true};
  const DetectionCurve both = MatchDetections(frames, 0.5);
  EXPECT_EQ(both.people, 2);
  ASSERT_EQ(both.matches.size(), 3u);  // the 0.6 duplicate falls on the ignored one: dropped
  EXPECT_TRUE(both.matches[2].true_positive);
  frames[1].people_ignored = {false};
  EXPECT_THROW(MatchDetections(frames, 0.5), core::Error);
}

}  // namespace
}  // namespace tofir::eval
