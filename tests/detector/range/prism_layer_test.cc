// The prism layer by hand: point probabilities where segments cross, one prism on a column of
// likely points with its features, and non-maximum suppression.
#include "detector/range/prism_layer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <utility>

namespace tofir::detector {
namespace {

TEST(PrismLayer, PointProbabilitiesAverageTheCrossingSegments) {
  const std::vector<ScanSegment> segments = {{ScanAxis::kRow, 1, 0, 4},
                                             {ScanAxis::kColumn, 2, 0, 3}};
  const core::ImageF p = PointProbabilities(5, 4, segments, {0.2, 0.8});
  EXPECT_FLOAT_EQ(p.at(2, 1), 0.5f);  // both
  EXPECT_FLOAT_EQ(p.at(0, 1), 0.2f);  // the row only
  EXPECT_FLOAT_EQ(p.at(2, 0), 0.8f);  // the column only
  EXPECT_TRUE(std::isnan(p.at(4, 3)));
}

// 100 points of probability 0.9 on a vertical line at (5.05, 0.05) from 0.1 to 1.9 m, and 50 of
// probability 0.1 on a wall 2 m to the left: one seed cell, one prism centred on its cell
// (5.1, 0.1) holding the line's points only.
// The prisms as step 5 defines them, by brute force: a prism per floor cell holding a candidate
// point (cells in (x, y) order), holding every point inside its box, in index order.
std::vector<std::pair<Eigen::Vector2d, std::vector<int>>> ReferencePrisms(
    const ScoredPoints& points, const PrismConfig& c) {
  std::set<std::pair<int, int>> seeds;
  for (std::size_t i = 0; i < points.points_V.size(); ++i) {
    if (points.probability[i] >= c.candidate_probability) {
      seeds.insert({static_cast<int>(std::floor(points.points_V[i].x() / c.prism_step_m)),
                    static_cast<int>(std::floor(points.points_V[i].y() / c.prism_step_m))});
    }
  }
  std::vector<std::pair<Eigen::Vector2d, std::vector<int>>> out;
  for (const auto& seed : seeds) {
    const Eigen::Vector2d centre((seed.first + 0.5) * c.prism_step_m,
                                 (seed.second + 0.5) * c.prism_step_m);
    std::vector<int> inside;
    for (std::size_t i = 0; i < points.points_V.size(); ++i) {
      const core::Vec3& p = points.points_V[i];
      if (std::abs(p.x() - centre.x()) <= 0.5 * c.prism_width_m &&
          std::abs(p.y() - centre.y()) <= 0.5 * c.prism_width_m && p.z() >= 0 &&
          p.z() <= c.prism_height_m) {
        inside.push_back(static_cast<int>(i));
      }
    }
    if (!inside.empty()) out.push_back({centre, inside});
  }
  return out;
}

// Random points in two clusters, `apart_m` from each other: 30 m apart the seeds share one dense
// grid, 300 m apart they spread too far for one and are looked up in a sorted list. Both give
// the reference's prisms.
void ExpectReferencePrisms(double apart_m) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> xy(-1.5, 1.5), z(-0.3, 2.6), prob(0, 1);
  ScoredPoints points;
  for (int i = 0; i < 3000; ++i) {
    const double offset = i % 2 == 0 ? 0.0 : apart_m;
    points.points_V.push_back({5 + offset + xy(rng), xy(rng) + offset, z(rng)});
    points.probability.push_back(std::pow(prob(rng), 4));
  }
  points.points_R = points.points_V;
  const PrismConfig config;
  const std::vector<Prism> prisms = CandidatePrisms(points, config, PrismFeatureSet::kLayered);
  const auto want = ReferencePrisms(points, config);
  ASSERT_EQ(prisms.size(), want.size());
  for (std::size_t k = 0; k < prisms.size(); ++k) {
    EXPECT_EQ(prisms[k].centre_V, want[k].first) << k;
    EXPECT_EQ(prisms[k].points, want[k].second) << k;
  }
}

TEST(PrismLayer, CandidatesAreTheDefinitionsOnADenseGrid) { ExpectReferencePrisms(30.0); }
TEST(PrismLayer, CandidatesAreTheDefinitionsWhenSeedsSpreadFar) { ExpectReferencePrisms(300.0); }

TEST(PrismLayer, OnePrismOnALikelyColumnWithItsFeatures) {
  ScoredPoints points;
  for (int i = 0; i < 100; ++i) {
    points.points_V.push_back({5.05, 0.05, 0.1 + 1.8 * i / 99.0});
    points.probability.push_back(0.9);
  }
  for (int i = 0; i < 50; ++i) {
    points.points_V.push_back({4.0 + 0.04 * i, 2.0, 1.0});
    points.probability.push_back(0.1);
  }
  points.points_R = points.points_V;
  const std::vector<Prism> prisms =
      CandidatePrisms(points, PrismConfig{}, PrismFeatureSet::kLayered);
  ASSERT_EQ(prisms.size(), 1u);
  const Prism& p = prisms[0];
  EXPECT_NEAR(p.centre_V.x(), 5.1, 1e-12);
  EXPECT_NEAR(p.centre_V.y(), 0.1, 1e-12);
  EXPECT_EQ(p.points.size(), 100u);
  ASSERT_EQ(p.features.size(), 18);
  EXPECT_NEAR(p.features(0), std::log1p(100.0), 1e-12);
  EXPECT_NEAR(p.features(1), 0.9, 1e-12);  // mean
  EXPECT_NEAR(p.features(2), 0.9, 1e-12);  // max
  EXPECT_NEAR(p.features(3), 0.0, 1e-9);   // spread
  EXPECT_NEAR(p.features(4), 1.0, 1e-12);  // all >= 0.5
  EXPECT_NEAR(p.features(9), 1.0, 1e-12);  // all in the top bin
  // Layers 0-0.5, 0.5-1, 1-1.5, 1.5 m up: z = 0.1 + 1.8 i / 99 puts 22, 28, 27 and 23 points in
  // them.
  const double shares[4] = {22, 28, 27, 23};
  for (int l = 0; l < 4; ++l) {
    EXPECT_NEAR(p.features(10 + 2 * l), 0.9, 1e-12) << l;
    EXPECT_NEAR(p.features(11 + 2 * l), shares[l] / 100.0, 1e-12) << l;
  }
  EXPECT_NEAR(MeanProbability(p, points), 0.9, 1e-12);
  EXPECT_EQ(PrismFeatureNames(PrismFeatureSet::kPaper).size(), 10u);
}

TEST(PrismLayer, SuppressionKeepsTheStrongestPerNeighbourhood) {
  std::vector<Prism> prisms(4);
  prisms[0].centre_V = {5.0, 0.0}, prisms[0].score = 0.7;
  prisms[1].centre_V = {5.3, 0.0}, prisms[1].score = 0.9;  // suppresses 0 (0.3 m)
  prisms[2].centre_V = {6.0, 0.0}, prisms[2].score = 0.6;  // 0.7 m from 1: kept
  prisms[3].centre_V = {6.2, 0.2}, prisms[3].score = 0.2;  // 0.28 m from 2: dropped
  const std::vector<Prism> kept = SuppressNonMaxima(prisms, PrismConfig{});
  ASSERT_EQ(kept.size(), 2u);
  EXPECT_EQ(kept[0].score, 0.9);
  EXPECT_EQ(kept[1].score, 0.6);
}

}  // namespace
}  // namespace tofir::detector
