// The second layer: trained on the columns of its feature set, scores the full layered vector,
// and its model file round-trips exactly.
#include "detector/range/prism_classifier.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "core/rng.h"
#include "tests/test_util.h"

namespace tofir::detector {
namespace {

// 400 prisms with 18 layered features; the person's have a high mean (column 1) and a high
// torso layer (column 14, layer 2's mean) that only the layered set sees.
void Prisms(uint64_t seed, Eigen::MatrixXd* X, Eigen::VectorXi* y) {
  core::Rng rng(seed);
  *X = Eigen::MatrixXd(400, 18);
  *y = Eigen::VectorXi(400);
  for (int i = 0; i < 400; ++i) {
    (*y)(i) = i % 2;
    for (int c = 0; c < 18; ++c) (*X)(i, c) = rng.Normal();
    (*X)(i, 1) += 0.5 * (*y)(i);
    (*X)(i, 14) += 2.0 * (*y)(i);
  }
}

TEST(PrismClassifier, TheLayeredSetSeesWhatThePaperSetCannot) {
  Eigen::MatrixXd X, Xt;
  Eigen::VectorXi y, yt;
  Prisms(1, &X, &y);
  Prisms(2, &Xt, &yt);
  const PrismClassifier paper = TrainPrismClassifier(X, y, PrismFeatureSet::kPaper, {});
  const PrismClassifier layered = TrainPrismClassifier(X, y, PrismFeatureSet::kLayered, {});
  EXPECT_EQ(paper.model.weights.size(), 10);
  EXPECT_EQ(layered.model.weights.size(), 18);
  int right_paper = 0, right_layered = 0;
  for (int i = 0; i < Xt.rows(); ++i) {
    right_paper += (paper.Score(Xt.row(i).transpose()) > 0.5) == yt(i);
    right_layered += (layered.Score(Xt.row(i).transpose()) > 0.5) == yt(i);
  }
  // The mean's 0.5 sigma shift alone: about 60 % right; with the torso layer's 2 sigma over 80 %.
  EXPECT_LT(right_paper, 0.7 * Xt.rows());
  EXPECT_GT(right_layered, 0.8 * Xt.rows());

  const std::string path = (testing::TempDir("prism_classifier") / "p.yml.gz").string();
  layered.Save(path);
  const PrismClassifier back = PrismClassifier::Load(path);
  EXPECT_EQ(back.set, PrismFeatureSet::kLayered);
  for (int i = 0; i < 20; ++i) {
    EXPECT_EQ(back.Score(Xt.row(i).transpose()), layered.Score(Xt.row(i).transpose()));
  }
  EXPECT_THROW(PrismClassifier::Load(path + ".missing"), core::Error);
}

}  // namespace
}  // namespace tofir::detector
