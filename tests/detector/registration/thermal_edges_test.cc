// The thermal edge field of detector/registration/thermal_edges.h against its closed forms.
#include "detector/registration/thermal_edges.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace tofir::detector {
namespace {

TEST(InverseDistanceTransform, OneEdgePixelDecaysAsGammaToTheChessboardDistance) {
  cv::Mat edges = cv::Mat::zeros(101, 101, CV_32F);
  edges.at<float>(50, 50) = 1;
  const double radius = 4;
  const cv::Mat d = InverseDistanceTransform(edges, radius);
  const double gamma = std::exp(-1 / radius);
  EXPECT_NEAR(d.at<float>(50, 50), 1.0, 1e-6);  // alpha + (1 - alpha)
  for (const auto& [x, y] : {std::pair{51, 50}, {53, 47}, {60, 58}, {50, 62}}) {
    const int chessboard = std::max(std::abs(x - 50), std::abs(y - 50));
    EXPECT_NEAR(d.at<float>(y, x), (2.0 / 3) * std::pow(gamma, chessboard), 1e-5) << x << " " << y;
  }
  // Beyond radius ln(100) the spread stops (under 1 % of the edge).
  EXPECT_EQ(d.at<float>(50, 0), 0.0f);
}

TEST(ThermalEdgeMap, AStepPeaksAtTheStepAndIsZeroAwayFromIt) {
  core::ImageF image(60, 40);
  for (int y = 0; y < 40; ++y) {
    for (int x = 0; x < 60; ++x) image.at(x, y) = x < 30 ? 300.0f : 305.0f;
  }
  const cv::Mat e = ThermalEdgeMap(image);
  const int row = 20;
  EXPECT_FLOAT_EQ(e.at<float>(row, 29), 1.0f);
  EXPECT_FLOAT_EQ(e.at<float>(row, 30), 1.0f);
  EXPECT_FLOAT_EQ(e.at<float>(row, 10), 0.0f);
  EXPECT_FLOAT_EQ(e.at<float>(row, 50), 0.0f);
}

TEST(ThermalEdgeMap, InvalidPixelsMakeNoEdges) {
  core::ImageF image(60, 40, 1, 300.0f);
  for (int y = 10; y < 20; ++y) {
    for (int x = 10; x < 20; ++x) image.at(x, y) = std::numeric_limits<float>::quiet_NaN();
  }
  EXPECT_EQ(cv::countNonZero(ThermalEdgeMap(image)), 0);
}

}  // namespace
}  // namespace tofir::detector
