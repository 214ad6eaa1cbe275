// The banded segment classifier: each elevation band learns its own rule, a one-class band falls
// back to its prior, and a model file round-trips exactly and is refused when foreign.
#include "detector/range/segment_classifier.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "core/error.h"
#include "core/rng.h"
#include "tests/test_util.h"

namespace tofir::detector {
namespace {

constexpr RangeFeatureSet kSet = RangeFeatureSet::kShape;

// Below 1 m a person's segments have feature 0 > 0, above it feature 1 > 0 (18 shape features,
// the rest noise); above 2 m nothing is a person.
std::vector<LabelledSegment> Segments(uint64_t seed) {
  core::Rng rng(seed);
  const int dims = static_cast<int>(SegmentFeatureNames(kSet).size());
  std::vector<LabelledSegment> out;
  for (int i = 0; i < 600; ++i) {
    LabelledSegment s;
    s.features = Eigen::VectorXd(dims);
    for (int d = 0; d < dims; ++d) s.features(d) = rng.Normal();
    s.height_m = rng.Uniform(0.0, 2.5);
    const int informative = s.height_m < 1.0 ? 0 : 1;
    s.label = s.height_m < 2.0 && s.features(informative) > 0 ? 1 : 0;
    out.push_back(s);
  }
  return out;
}

TEST(SegmentClassifier, EachBandLearnsItsRule) {
  const SegmentClassifier c = TrainSegmentClassifier(Segments(3), kSet, {1.0, 2.0}, {});
  ASSERT_EQ(c.band_count(), 3);
  EXPECT_EQ(c.BandOf(0.3), 0);
  EXPECT_EQ(c.BandOf(1.0), 1);
  EXPECT_EQ(c.BandOf(2.4), 2);
  // "low": feature 0 says person, feature 1 says not; "high" the other way round.
  Eigen::VectorXd low = Eigen::VectorXd::Zero(18), high = low;
  low << 1.5, -1.5, Eigen::VectorXd::Zero(16);
  high << -1.5, 1.5, Eigen::VectorXd::Zero(16);
  EXPECT_GT(c.Probability(low, 0.5), 0.9);
  EXPECT_LT(c.Probability(high, 0.5), 0.1);
  EXPECT_GT(c.Probability(high, 1.5), 0.9);
  EXPECT_LT(c.Probability(low, 1.5), 0.1);
  // Above 2 m: no positives, the prior (1 / (n + 1) odds).
  EXPECT_LT(c.Probability(low, 2.2), 0.02);
  // On fresh segments, 90 % correct at 0.5.
  int right = 0;
  const std::vector<LabelledSegment> test = Segments(4);
  for (const LabelledSegment& s : test)
    right += (c.Probability(s.features, s.height_m) > 0.5) == s.label;
  EXPECT_GT(right, 0.9 * test.size());
}

TEST(SegmentClassifier, ModelFileRoundTripsAndForeignFilesAreRefused) {
  const SegmentClassifier c = TrainSegmentClassifier(Segments(5), kSet, {1.0}, {});
  const std::filesystem::path dir = testing::TempDir("range_classifier_file");
  const std::string path = (dir / "range.yml.gz").string();
  c.Save(path);
  const SegmentClassifier back = SegmentClassifier::Load(path);
  EXPECT_EQ(back.feature_set(), kSet);
  EXPECT_EQ(back.band_edges_m(), std::vector<double>{1.0});
  for (const LabelledSegment& s : Segments(6)) {
    EXPECT_EQ(back.Probability(s.features, s.height_m), c.Probability(s.features, s.height_m));
  }
  const std::string foreign = (dir / "foreign.yml").string();
  std::ofstream(foreign) << "%YAML:1.0\nformat: something-else\n";
  try {
    SegmentClassifier::Load(foreign);
    FAIL() << "no error";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("foreign.yml: key 'format'"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(SegmentClassifier::Load((dir / "missing.yml").string()), core::Error);
  EXPECT_THROW(ParseRangeFeatureSet("depth"), core::Error);
}

}  // namespace
}  // namespace tofir::detector
