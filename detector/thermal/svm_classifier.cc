#include "detector/thermal/svm_classifier.h"

#include <cmath>

#include "core/error.h"
#include "detector/thermal/validation.h"

namespace tofir::detector {
namespace {

constexpr double kCs[] = {0.3, 1, 3, 10, 30, 100};
// gamma in units of 1 / 85 (the mean squared norm of the descriptor is about 85: unit-RMS
// components and standardised region features).
constexpr double kGammas[] = {0.125, 0.25, 0.5, 1, 2, 4};

cv::Mat Responses(const std::vector<int>& labels) {
  cv::Mat r(static_cast<int>(labels.size()), 1, CV_32S);
  for (int i = 0; i < r.rows; ++i) r.at<int>(i) = labels[i] != 0 ? 1 : -1;
  return r;
}

std::vector<double> RawScores(const cv::ml::SVM& svm, const cv::Mat& features) {
  cv::Mat out;
  svm.predict(features, out, cv::ml::StatModel::RAW_OUTPUT);
  std::vector<double> scores(out.rows);
  for (int i = 0; i < out.rows; ++i) scores[i] = out.at<float>(i);
  return scores;
}

}  // namespace

void SvmClassifier::Train(const LabelledRois& train, const LabelledRois& validation,
                          uint64_t /*seed: libsvm-style SMO is deterministic*/) {
  if (train.positives() == 0 || train.positives() == static_cast<int>(train.rois.size())) {
    throw core::Error("svm: the training data needs both classes");
  }
  descriptor_.Train(train);
  const cv::Mat features = descriptor_.Describe(train.rois);
  const cv::Mat val_features = descriptor_.Describe(validation.rois);
  const cv::Mat responses = Responses(train.labels);

  double best_auc = -1;
  for (double c : kCs) {
    for (double g : kGammas) {
      cv::Ptr<cv::ml::SVM> svm = cv::ml::SVM::create();
      svm->setType(cv::ml::SVM::C_SVC);
      svm->setKernel(cv::ml::SVM::RBF);
      svm->setC(c);
      svm->setGamma(g / RoiDescriptor::kSize);
      svm->setTermCriteria(
          cv::TermCriteria(cv::TermCriteria::MAX_ITER + cv::TermCriteria::EPS, 20000, 1e-5));
      svm->train(cv::ml::TrainData::create(features, cv::ml::ROW_SAMPLE, responses));
      // OpenCV's raw output has the sign of its internal class order: fix it on training data.
      const std::vector<double> train_scores = RawScores(*svm, features);
      double mean_person = 0, mean_other = 0;
      for (std::size_t i = 0; i < train_scores.size(); ++i) {
        (train.labels[i] != 0 ? mean_person : mean_other) += train_scores[i];
      }
      mean_person /= train.positives();
      mean_other /= static_cast<double>(train.rois.size() - train.positives());
      const float sign = mean_person >= mean_other ? 1.0f : -1.0f;
      std::vector<double> scores = RawScores(*svm, val_features);
      for (double& s : scores) s *= sign;
      const double auc = RankAuc(scores, validation.labels);
      if (auc > best_auc) {
        best_auc = auc;
        svm_ = svm;
        sign_ = sign;
        threshold_ = YoudenThreshold(scores, validation.labels);
      }
    }
  }
}

double SvmClassifier::Score(const RoiSample& roi) const {
  float y[RoiDescriptor::kSize];
  descriptor_.Describe(roi, y);
  const cv::Mat sample(1, RoiDescriptor::kSize, CV_32F, y);
  return sign_ * svm_->predict(sample, cv::noArray(), cv::ml::StatModel::RAW_OUTPUT);
}

void SvmClassifier::Write(cv::FileStorage& fs) const {
  descriptor_.Write(fs);
  fs << "sign" << sign_ << "threshold" << threshold_;
  fs << "svm"
     << "{";
  svm_->write(fs);
  fs << "}";
}

void SvmClassifier::Read(const cv::FileNode& model, const std::string& file) {
  descriptor_.Read(model, file);
  sign_ = static_cast<float>(ReadRealKey(model, "sign", file));
  threshold_ = ReadRealKey(model, "threshold", file);
  if (sign_ != 1.0f && sign_ != -1.0f) throw core::Error(file + ": key 'model.sign' must be +-1");
  const cv::FileNode node = model["svm"];
  if (!node.isMap()) throw core::Error(file + ": key 'model.svm' missing or not a map");
  svm_ = cv::ml::SVM::create();
  svm_->read(node);
  if (svm_->getSupportVectors().empty() || svm_->getVarCount() != RoiDescriptor::kSize) {
    throw core::Error(file + ": key 'model.svm' is not a trained " +
                      std::to_string(RoiDescriptor::kSize) + "-feature SVM");
  }
}

}  // namespace tofir::detector
