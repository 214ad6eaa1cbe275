#include "detector/thermal/mlp_classifier.h"

#include <cmath>
#include <limits>
#include <numeric>

#include "core/error.h"
#include "core/rng.h"
#include "detector/thermal/validation.h"

namespace tofir::detector {
namespace {

constexpr int kTrainings = 3;  // the paper keeps the best of three
constexpr int kEpochs = 40;    // back-propagation passes over the training data
constexpr double kLearningRate = 0.01;
constexpr double kMomentum = 0.1;

// Rows of `m` in a seeded random order (Fisher-Yates).
cv::Mat ShuffleRows(const cv::Mat& m, const std::vector<int>& order) {
  cv::Mat out(m.rows, m.cols, m.type());
  for (int i = 0; i < m.rows; ++i) m.row(order[i]).copyTo(out.row(i));
  return out;
}

std::vector<int> SeededOrder(int n, uint64_t seed, int run) {
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  core::Rng rng(core::HashKey({seed, 0x6d6c70ull, static_cast<uint64_t>(run)}));
  for (int i = n - 1; i > 0; --i) std::swap(order[i], order[rng.Below(i + 1)]);
  return order;
}

cv::Mat Targets(const std::vector<int>& labels) {
  cv::Mat t(static_cast<int>(labels.size()), 1, CV_32F);
  for (int i = 0; i < t.rows; ++i) t.at<float>(i) = labels[i] != 0 ? 1.0f : -1.0f;
  return t;
}

}  // namespace

void MlpClassifier::Train(const LabelledRois& train, const LabelledRois& validation,
                          uint64_t seed) {
  if (train.positives() == 0 || train.positives() == static_cast<int>(train.rois.size())) {
    throw core::Error("mlp: the training data needs both classes");
  }
  // The descriptor's components share one scale (as for the SVM): ANN_MLP's own per-input
  // standardisation would blow the noise components up to the size of the leading ones.
  descriptor_.Train(train);
  const cv::Mat features = descriptor_.Describe(train.rois);
  const cv::Mat targets = Targets(train.labels);
  const cv::Mat val_features = descriptor_.Describe(validation.rois);
  const cv::Mat val_targets = Targets(validation.labels);

  double best_error = std::numeric_limits<double>::infinity();
  for (int run = 0; run < kTrainings; ++run) {
    // Each training sees the samples in its own seeded order (ANN_MLP's initial weights come
    // from its own fixed generator; OpenCV's global one is seeded too, for safety).
    const std::vector<int> order = SeededOrder(features.rows, seed, run);
    cv::theRNG().state = core::HashKey({seed, 0x6d6c70ull, static_cast<uint64_t>(run), 1});
    cv::Ptr<cv::ml::ANN_MLP> mlp = cv::ml::ANN_MLP::create();
    mlp->setLayerSizes(std::vector<int>{RoiDescriptor::kSize, kHidden, 1});
    mlp->setActivationFunction(cv::ml::ANN_MLP::SIGMOID_SYM, 1.0, 1.0);
    mlp->setTrainMethod(cv::ml::ANN_MLP::BACKPROP, kLearningRate, kMomentum);
    mlp->setTermCriteria(
        cv::TermCriteria(cv::TermCriteria::MAX_ITER + cv::TermCriteria::EPS, kEpochs, 1e-6));
    mlp->train(cv::ml::TrainData::create(ShuffleRows(features, order), cv::ml::ROW_SAMPLE,
                                         ShuffleRows(targets, order)),
               cv::ml::ANN_MLP::NO_INPUT_SCALE);
    // Validation error: the mean of the two classes' mean squared errors (people are rare, and
    // a plain mean would favour a network that calls everything background).
    cv::Mat out;
    mlp->predict(val_features, out);
    double sum[2] = {0, 0}, count[2] = {0, 0};
    for (int i = 0; i < out.rows; ++i) {
      const double e = out.at<float>(i) - val_targets.at<float>(i);
      const int c = validation.labels[i] != 0;
      sum[c] += e * e;
      count[c] += 1;
    }
    const double error =
        0.5 * (sum[0] / std::max(1.0, count[0]) + sum[1] / std::max(1.0, count[1]));
    if (error < best_error) {
      best_error = error;
      mlp_ = mlp;
    }
  }
  Fold("<trained>");
  std::vector<double> scores;
  for (const RoiSample& roi : validation.rois) scores.push_back(Score(roi));
  threshold_ = YoudenThreshold(scores, validation.labels);
}

void MlpClassifier::Fold(const std::string& file) {
  const int n = RoiDescriptor::kSize;
  const std::vector<int> expected = {n, kHidden, 1};
  const cv::Mat sizes = mlp_->getLayerSizes();
  std::vector<int> got;
  for (int i = 0; i < static_cast<int>(sizes.total()); ++i) got.push_back(sizes.at<int>(i));
  if (got != expected) {
    throw core::Error(file + ": key 'model.ann' is not an " + std::to_string(n) + "-12-1 network");
  }
  // ANN_MLP's weights: [0] input scale (a_i, b_i) pairs, [1] layer 1 (86 x 12, last row bias),
  // [2] layer 2 (13 x 1), [3] output scale (a, b).
  cv::Mat in_scale, w1, w2, out_scale;
  mlp_->getWeights(0).convertTo(in_scale, CV_64F);
  mlp_->getWeights(1).convertTo(w1, CV_64F);
  mlp_->getWeights(2).convertTo(w2, CV_64F);
  mlp_->getWeights(3).convertTo(out_scale, CV_64F);
  if (in_scale.total() != static_cast<std::size_t>(2 * n) || w1.rows != n + 1 ||
      w1.cols != kHidden || w2.rows != kHidden + 1 || w2.cols != 1 || out_scale.total() != 2) {
    throw core::Error(file + ": key 'model.ann' has weights of the wrong shape");
  }
  // Hidden pre-activation: sum_i w1(i, j) (a_i d_i + b_i) + bias_j over the descriptor d, whose
  // first 80 entries are s E (x - mean) and last five (f_d - mu_d) / sigma_d:
  //   = sum_k M(j, k) x_k + sum_d R(j, d) f_d + c_j,  M(j, :) = sum_i w1(i, j) a_i s E(i, :),
  //   R(j, d) = w1(80 + d, j) a_(80+d) / sigma_d,
  //   c_j = bias_j + sum_i w1(i, j) b_i - sum_i w1(i, j) a_i s (E mean)_i - sum_d R(j, d) mu_d.
  const PcaFeatures& pca = descriptor_.pca();
  const int components = PcaFeatures::kComponents;
  const auto& basis = pca.basis();
  const Eigen::VectorXd basis_mean = (basis * pca.mean()).cast<double>();
  Eigen::MatrixXd folded = Eigen::MatrixXd::Zero(kHidden, PcaFeatures::kInputs);
  for (int j = 0; j < kHidden; ++j) {
    double c = w1.at<double>(n, j);
    for (int i = 0; i < n; ++i) c += w1.at<double>(i, j) * in_scale.at<double>(2 * i + 1);
    for (int i = 0; i < components; ++i) {
      const double a = in_scale.at<double>(2 * i) * descriptor_.component_scale();
      const double w = w1.at<double>(i, j);
      folded.row(j) += (w * a) * basis.row(i).cast<double>();
      c -= w * a * basis_mean(i);
    }
    for (int d = 0; d < kRoiFeatureCount; ++d) {
      const int i = components + d;
      const double r = w1.at<double>(i, j) * in_scale.at<double>(2 * i) / descriptor_.region_std(d);
      region_weights_(j, d) = static_cast<float>(r);
      c -= r * descriptor_.region_mean(d);
    }
    hidden_bias_(j) = static_cast<float>(c);
    output_weights_(j) = static_cast<float>(w2.at<double>(j, 0));
  }
  hidden_weights_ = folded.cast<float>();
  output_bias_ = static_cast<float>(w2.at<double>(kHidden, 0));
  alpha_ = 1.0f;
  beta_ = 1.0f;
  out_scale_ = static_cast<float>(out_scale.at<double>(0));
  out_shift_ = static_cast<float>(out_scale.at<double>(1));
}

float MlpClassifier::ScoreInput(const float* x, const RoiFeatures& region) const {
  Eigen::Map<const Eigen::VectorXf> in(x, PcaFeatures::kInputs);
  const Eigen::Matrix<float, kRoiFeatureCount, 1> f =
      Eigen::Map<const Eigen::Matrix<double, kRoiFeatureCount, 1>>(region.data()).cast<float>();
  Eigen::Matrix<float, kHidden, 1> h = hidden_weights_ * in + region_weights_ * f + hidden_bias_;
  // ANN_MLP's symmetric sigmoid, as it computes it: beta (1 - e) / (1 + e), e = exp(-alpha x).
  for (int j = 0; j < kHidden; ++j) {
    const float e = std::exp(-alpha_ * h(j));
    h(j) = beta_ * (1.0f - e) / (1.0f + e);
  }
  const float o = output_weights_.dot(h) + output_bias_;
  const float e = std::exp(-alpha_ * o);
  return beta_ * (1.0f - e) / (1.0f + e) * out_scale_ + out_shift_;
}

double MlpClassifier::Score(const RoiSample& roi) const {
  float x[PcaFeatures::kInputs];
  PcaFeatures::Input(roi, x);
  return ScoreInput(x, ComputeRoiFeatures(roi));
}

std::vector<float> MlpClassifier::ScoreOpenCv(const std::vector<RoiSample>& rois) const {
  cv::Mat out;
  mlp_->predict(descriptor_.Describe(rois), out);
  return std::vector<float>(out.begin<float>(), out.end<float>());
}

void MlpClassifier::Write(cv::FileStorage& fs) const {
  descriptor_.Write(fs);
  fs << "threshold" << threshold_;
  fs << "ann"
     << "{";
  mlp_->write(fs);
  fs << "}";
}

void MlpClassifier::Read(const cv::FileNode& model, const std::string& file) {
  descriptor_.Read(model, file);
  threshold_ = ReadRealKey(model, "threshold", file);
  const cv::FileNode ann = model["ann"];
  if (!ann.isMap()) throw core::Error(file + ": key 'model.ann' missing or not a map");
  mlp_ = cv::ml::ANN_MLP::create();
  mlp_->read(ann);
  if (mlp_->getLayerSizes().empty()) {
    throw core::Error(file + ": key 'model.ann' is not a trained ANN_MLP");
  }
  Fold(file);
}

}  // namespace tofir::detector
