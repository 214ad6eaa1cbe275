// PcaFeatures against OpenCV's cv::PCA (the independent implementation): the fast Eigen projection
// equals cv::PCA::project on random data within float rounding, the basis is orthonormal, the mean
// is the inputs' mean, and a model survives a FileStorage round trip.
#include "detector/thermal/pca_features.h"

#include <gtest/gtest.h>

#include <cfloat>
#include <cmath>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/error.h"
#include "tests/test_util.h"

namespace tofir::detector {
namespace {

constexpr int kN = PcaFeatures::kInputs, kK = PcaFeatures::kComponents;

// A ROI whose patch is `rows` x `cols` uniform random values in [0, 1] (a smooth ramp added so
// that the leading components carry more than noise).
RoiSample RandomRoi(cv::RNG* rng, int rows, int cols) {
  RoiSample roi;
  roi.box = cv::Rect(0, 0, cols, rows);
  roi.patch.create(rows, cols, CV_32F);
  rng->fill(roi.patch, cv::RNG::UNIFORM, 0.0, 0.5);
  const float tilt = static_cast<float>(rng->uniform(0.0, 0.5));
  for (int y = 0; y < rows; ++y) {
    for (int x = 0; x < cols; ++x) roi.patch.at<float>(y, x) += tilt * y / rows;
  }
  roi.mask = cv::Mat(rows, cols, CV_8U, cv::Scalar(255));
  roi.area_px = rows * cols;
  return roi;
}

LabelledRois RandomRois(int count, uint64_t seed) {
  cv::RNG rng(seed);
  LabelledRois rois;
  for (int i = 0; i < count; ++i) {
    rois.rois.push_back(RandomRoi(&rng, 30 + i % 40, 12 + i % 17));
    rois.labels.push_back(i % 2);
  }
  return rois;
}

const PcaFeatures& Trained() {
  static const PcaFeatures features = [] {
    PcaFeatures f;
    f.Train(RandomRois(150, 7));
    return f;
  }();
  return features;
}

TEST(PcaFeatures, ProjectEqualsOpenCvProjectOnRandomData) {
  const PcaFeatures& f = Trained();
  const LabelledRois test = RandomRois(25, 99);
  const cv::Mat inputs = PcaFeatures::Inputs(test.rois);
  ASSERT_EQ(inputs.rows, 25);
  ASSERT_EQ(inputs.cols, kN);
  for (int i = 0; i < inputs.rows; ++i) {
    std::vector<float> y(kK);
    f.Project(inputs.ptr<float>(i), y.data());
    const cv::Mat expected = f.pca().project(inputs.row(i));
    ASSERT_EQ(expected.cols, kK);
    for (int r = 0; r < kK; ++r) {
      // Both sides sum kN float products in their own order; each ordering's error is within
      // gamma_n = n eps of the sum of the products' magnitudes (Higham, Accuracy and Stability,
      // 3.1), so the two differ by at most 2 n eps sum |e_rj (x_j - m_j)|.
      double magnitude = 0;
      for (int j = 0; j < kN; ++j) {
        magnitude += std::abs(f.basis()(r, j) * (inputs.at<float>(i, j) - f.mean()(j)));
      }
      EXPECT_NEAR(y[r], expected.at<float>(0, r), 2.0 * kN * FLT_EPSILON * magnitude)
          << "roi " << i << " component " << r;
    }
  }
}

TEST(PcaFeatures, BasisIsOrthonormalAndMeanIsTheInputsMean) {
  const PcaFeatures& f = Trained();
  ASSERT_EQ(f.basis().rows(), kK);
  ASSERT_EQ(f.basis().cols(), kN);
  // E E^T = I: each entry sums kN float products of unit-norm rows, within a few hundred eps.
  const Eigen::MatrixXd gram = f.basis().cast<double>() * f.basis().cast<double>().transpose();
  EXPECT_LT((gram - Eigen::MatrixXd::Identity(kK, kK)).cwiseAbs().maxCoeff(), 1e-4);
  // The mean, recomputed in double from the inputs, to float rounding of values in [0, 1].
  const cv::Mat inputs = PcaFeatures::Inputs(RandomRois(150, 7).rois);
  for (int j = 0; j < kN; ++j) {
    double sum = 0;
    for (int i = 0; i < inputs.rows; ++i) sum += inputs.at<float>(i, j);
    EXPECT_NEAR(f.mean()(j), sum / inputs.rows, 1e-6);
  }
}

// y = E (x - mean): the mean projects to 0, the mean plus s times component k to s e_k.
TEST(PcaFeatures, ProjectionOfMeanAndOfAComponent) {
  const PcaFeatures& f = Trained();
  std::vector<float> x(kN), y(kK);
  for (int j = 0; j < kN; ++j) x[j] = f.mean()(j);
  f.Project(x.data(), y.data());
  for (int r = 0; r < kK; ++r) EXPECT_EQ(y[r], 0.0f);
  const int k = 3;
  const float s = 2.5f;
  for (int j = 0; j < kN; ++j) x[j] = f.mean()(j) + s * f.basis()(k, j);
  f.Project(x.data(), y.data());
  // Within the orthonormality residual (1e-4, above) times s, plus rounding of x.
  for (int r = 0; r < kK; ++r) EXPECT_NEAR(y[r], r == k ? s : 0.0f, 5e-4) << r;
}

TEST(PcaFeatures, InputIsTheBilinearResampleOfThePatchOverItsPeak) {
  // A constant patch resamples to the constant, 1 over its peak; a patch of the input size is
  // copied, divided by its peak.
  RoiSample roi;
  roi.patch = cv::Mat(33, 17, CV_32F, cv::Scalar(0.625));
  std::vector<float> x(kN);
  PcaFeatures::Input(roi, x.data());
  for (float v : x) EXPECT_FLOAT_EQ(v, 1.0f);
  cv::RNG rng(3);
  roi = RandomRoi(&rng, PcaFeatures::kHeight, PcaFeatures::kWidth);
  double peak = 0;
  cv::minMaxLoc(roi.patch, nullptr, &peak);
  PcaFeatures::Input(roi, x.data());
  for (int y = 0; y < PcaFeatures::kHeight; ++y) {
    for (int c = 0; c < PcaFeatures::kWidth; ++c) {
      EXPECT_EQ(x[y * PcaFeatures::kWidth + c],
                roi.patch.at<float>(y, c) / static_cast<float>(peak));
    }
  }
}

TEST(PcaFeatures, TooFewTrainingRoisIsAnError) {
  PcaFeatures f;
  try {
    f.Train(RandomRois(kK - 1, 1));
    FAIL() << "no error";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("at least 80"), std::string::npos) << e.what();
  }
}

TEST(PcaFeatures, FileStorageRoundTripProjectsIdentically) {
  const PcaFeatures& f = Trained();
  const std::string path = (testing::TempDir("pca_features") / "pca.yml").string();
  {
    cv::FileStorage fs(path, cv::FileStorage::WRITE | cv::FileStorage::BASE64);
    f.Write(fs);
  }
  PcaFeatures g;
  cv::FileStorage fs(path, cv::FileStorage::READ);
  for (const char* key : {"pca_mean", "pca_eigenvectors", "pca_eigenvalues"}) {
    EXPECT_FALSE(fs[key].empty()) << key;
  }
  g.Read(fs.root(), path);
  const cv::Mat inputs = PcaFeatures::Inputs(RandomRois(5, 11).rois);
  for (int i = 0; i < inputs.rows; ++i) {
    std::vector<float> a(kK), b(kK);
    f.Project(inputs.ptr<float>(i), a.data());
    g.Project(inputs.ptr<float>(i), b.data());
    EXPECT_EQ(a, b);  // float32 matrices are stored exactly
  }
}

// A model whose matrices have the wrong shape is refused, naming the file and the key.
TEST(PcaFeatures, ReadRefusesWrongShapesNamingFileAndKey) {
  const std::string path = (testing::TempDir("pca_features_bad") / "pca.yml").string();
  {
    cv::FileStorage fs(path, cv::FileStorage::WRITE);
    fs << "pca_mean" << cv::Mat(1, kN - 1, CV_32F, cv::Scalar(0)) << "pca_eigenvectors"
       << cv::Mat(kK, kN, CV_32F, cv::Scalar(0)) << "pca_eigenvalues"
       << cv::Mat(kK, 1, CV_32F, cv::Scalar(1));
  }
  cv::FileStorage fs(path, cv::FileStorage::READ);
  PcaFeatures f;
  try {
    f.Read(fs.root(), path);
    FAIL() << "no error";
  } catch (const core::Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find("pca_mean"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace tofir::detector
