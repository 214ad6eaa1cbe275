#include "eval/studies/range_training.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>

#include <opencv2/ml.hpp>

#include "core/error.h"
#include "core/progress.h"
#include "eval/metrics/roc.h"
#include "eval/studies/range_data.h"
#include "io/atomic_file.h"

namespace tofir::eval {

std::vector<detector::LabelledSegment> LabelSegments(const SplitRangeFrame& f,
                                                     detector::RangeFeatureSet set,
                                                     const detector::FlyingPixelConfig& flying,
                                                     const detector::ScanSegmentConfig& cuts) {
  const core::ImageF& points_C = f.data.points_C;
  detector::InfraredImage infrared;
  if (set == detector::RangeFeatureSet::kShapeAndInfrared) {
    infrared =
        detector::InfraredImage::FromFrame(f.data.thermal_frame, f.data.tof, *f.data.thermal);
  }
  const core::Transform X_FC = f.X_FR * f.data.tof.X_RS;
  std::vector<detector::LabelledSegment> out;
  for (const detector::ScanSegment& s :
       detector::ScanSegments(points_C, detector::KeptPixels(points_C, flying), cuts)) {
    detector::LabelledSegment l;
    l.features = detector::SegmentFeatures(points_C, s, set, &infrared);
    int on_person = 0;
    for (int k = 0; k < s.size(); ++k) on_person += f.person.at(s.X(k), s.Y(k)) >= 0;
    l.height_m = (X_FC * detector::SegmentCentroid(points_C, s)).z();
    l.label = 2 * on_person >= s.size() ? 1 : 0;
    out.push_back(std::move(l));
  }
  return out;
}

namespace {

namespace fs = std::filesystem;
using detector::LabelledSegment;
using detector::RangeFeatureSet;

// Every segment of the frames of one split.
std::vector<LabelledSegment> SplitSegments(const std::vector<SplitRangeFrame>& frames, Split which,
                                           RangeFeatureSet set,
                                           const detector::FlyingPixelConfig& flying,
                                           const detector::ScanSegmentConfig& cuts) {
  std::vector<LabelledSegment> out;
  for (const SplitRangeFrame& f : frames) {
    if (f.split != which) continue;
    std::vector<LabelledSegment> s = LabelSegments(f, set, flying, cuts);
    out.insert(out.end(), std::make_move_iterator(s.begin()), std::make_move_iterator(s.end()));
  }
  return out;
}

int Positives(const std::vector<LabelledSegment>& s) {
  int n = 0;
  for (const LabelledSegment& l : s) n += l.label;
  return n;
}

// ROC AUC of scores against labels; null when a class is missing.
nlohmann::json AucOrNull(const std::vector<double>& scores, const std::vector<int>& labels) {
  const int positives = static_cast<int>(std::count(labels.begin(), labels.end(), 1));
  if (positives == 0 || positives == static_cast<int>(labels.size())) return nullptr;
  return Auc(ComputeRoc(scores, labels));
}

nlohmann::json SegmentAuc(const detector::SegmentClassifier& c,
                          const std::vector<LabelledSegment>& segments) {
  std::vector<double> scores;
  std::vector<int> labels;
  for (const LabelledSegment& s : segments) {
    scores.push_back(c.Probability(s.features, s.height_m));
    labels.push_back(s.label);
  }
  return AucOrNull(scores, labels);
}

// Every k-th segment, k chosen so that at most `n` remain.
std::vector<LabelledSegment> Subsample(const std::vector<LabelledSegment>& s, int n) {
  const std::size_t per = static_cast<std::size_t>(std::max(1, n));
  const std::size_t step = std::max<std::size_t>(1, (s.size() + per - 1) / per);
  std::vector<LabelledSegment> out;
  for (std::size_t i = 0; i < s.size(); i += step) out.push_back(s[i]);
  return out;
}

Eigen::MatrixXd Matrix(const std::vector<LabelledSegment>& s) {
  Eigen::MatrixXd X(s.size(), s.empty() ? 0 : s[0].features.size());
  for (std::size_t i = 0; i < s.size(); ++i) X.row(static_cast<Eigen::Index>(i)) = s[i].features;
  return X;
}

// Standardised features as an OpenCV sample matrix (CV_32F, one row per segment).
cv::Mat SampleMatrix(const std::vector<LabelledSegment>& s, const detector::FeatureScaler& scaler) {
  cv::Mat m(static_cast<int>(s.size()), s.empty() ? 0 : static_cast<int>(s[0].features.size()),
            CV_32F);
  for (int i = 0; i < m.rows; ++i) {
    const Eigen::VectorXd x = scaler.Apply(s[i].features);
    for (int j = 0; j < m.cols; ++j) m.at<float>(i, j) = static_cast<float>(x(j));
  }
  return m;
}

std::vector<int> Labels(const std::vector<LabelledSegment>& s) {
  std::vector<int> labels;
  for (const LabelledSegment& l : s) labels.push_back(l.label);
  return labels;
}

// An RBF SVM's decision values (larger: the person class). RAW_OUTPUT's sign follows OpenCV's
// internal class order, so the orientation is fixed on the training samples.
struct TrainedSvm {
  cv::Ptr<cv::ml::SVM> svm;
  double sign = 1;
  std::vector<double> Scores(const cv::Mat& samples) const {
    cv::Mat raw;
    svm->predict(samples, raw, cv::ml::StatModel::RAW_OUTPUT);
    std::vector<double> out;
    for (int i = 0; i < raw.rows; ++i) out.push_back(sign * raw.at<float>(i, 0));
    return out;
  }
};

TrainedSvm TrainSvm(const cv::Mat& samples, const std::vector<int>& labels, double c,
                    double gamma) {
  cv::Mat responses(static_cast<int>(labels.size()), 1, CV_32S);
  for (int i = 0; i < responses.rows; ++i) responses.at<int>(i, 0) = labels[i] ? 1 : -1;
  TrainedSvm t;
  t.svm = cv::ml::SVM::create();
  t.svm->setType(cv::ml::SVM::C_SVC);
  t.svm->setKernel(cv::ml::SVM::RBF);
  t.svm->setC(c);
  t.svm->setGamma(gamma);
  t.svm->setTermCriteria(
      cv::TermCriteria(cv::TermCriteria::MAX_ITER | cv::TermCriteria::EPS, 100000, 1e-6));
  t.svm->train(samples, cv::ml::ROW_SAMPLE, responses);
  t.sign = Auc(ComputeRoc(t.Scores(samples), labels)) >= 0.5 ? 1 : -1;
  return t;
}

// The paper's comparison: an RBF SVM (OpenCV; C and gamma from a grid around scikit-learn's
// defaults C = 1, gamma = 1 / d, chosen by validation AUC) and an unbanded logistic regression,
// both trained on the same subsample of training segments and scored on the test segments.
nlohmann::json SvmVersusLogistic(const std::vector<LabelledSegment>& train,
                                 const std::vector<LabelledSegment>& validation,
                                 const std::vector<LabelledSegment>& test,
                                 const RangeTrainingOptions& o) {
  if (validation.empty() || test.empty()) return nullptr;
  const std::vector<LabelledSegment> sample = Subsample(train, o.svm_subsample);
  const std::vector<int> y = Labels(sample);
  const int positives = static_cast<int>(std::count(y.begin(), y.end(), 1));
  if (positives == 0 || positives == static_cast<int>(y.size())) return nullptr;
  const detector::FeatureScaler scaler = detector::FeatureScaler::Fit(Matrix(sample));
  const detector::LogisticModel logistic =
      detector::TrainLogistic(scaler.Apply(Matrix(sample)),
                              Eigen::Map<const Eigen::VectorXi>(y.data(), y.size()), o.logistic)
          .model;
  const cv::Mat samples = SampleMatrix(sample, scaler);
  const cv::Mat validation_samples = SampleMatrix(validation, scaler);
  const double d = static_cast<double>(samples.cols);
  TrainedSvm best;
  double best_auc = -1, best_c = 0, best_gamma = 0;
  for (const double c : {0.1, 1.0, 10.0, 100.0}) {
    for (const double gamma : {0.3 / d, 1.0 / d, 3.0 / d, 10.0 / d}) {
      const TrainedSvm svm = TrainSvm(samples, y, c, gamma);
      const nlohmann::json auc = AucOrNull(svm.Scores(validation_samples), Labels(validation));
      if (auc.is_number() && auc.get<double>() > best_auc) {
        best = svm;
        best_auc = auc.get<double>();
        best_c = c;
        best_gamma = gamma;
      }
    }
  }
  if (!best.svm) return nullptr;
  std::vector<double> logistic_scores;
  for (const LabelledSegment& s : test) {
    logistic_scores.push_back(logistic.Probability(scaler.Apply(s.features)));
  }
  return {{"train_segments", sample.size()},
          {"svm_c", best_c},
          {"svm_gamma", best_gamma},
          {"support_vectors", best.svm->getSupportVectors().rows},
          {"logistic_test_auc", AucOrNull(logistic_scores, Labels(test))},
          {"svm_test_auc", AucOrNull(best.Scores(SampleMatrix(test, scaler)), Labels(test))}};
}

// Step 1: the flying-pixel threshold whose shape classifier ranks validation segments best.
double ChooseFlyingPixelThreshold(const std::vector<SplitRangeFrame>& frames,
                                  const RangeTrainingOptions& o, nlohmann::json* report) {
  double best = detector::FlyingPixelConfig{}.max_z_variance_m2, best_auc = -1;
  nlohmann::json tried = nlohmann::json::array();
  for (const double threshold : o.flying_pixel_candidates_m2) {
    detector::FlyingPixelConfig flying;
    flying.max_z_variance_m2 = threshold;
    const std::vector<LabelledSegment> train =
        SplitSegments(frames, Split::kTrain, RangeFeatureSet::kShape, flying, o.detector.segments);
    const std::vector<LabelledSegment> validation = SplitSegments(
        frames, Split::kValidation, RangeFeatureSet::kShape, flying, o.detector.segments);
    const detector::SegmentClassifier c = detector::TrainSegmentClassifier(
        train, RangeFeatureSet::kShape, o.band_edges_m, o.logistic);
    const nlohmann::json auc = SegmentAuc(c, validation);
    tried.push_back({{"max_z_variance_m2", threshold}, {"validation_auc", auc}});
    if (auc.is_number() && auc.get<double>() > best_auc) {
      best_auc = auc.get<double>();
      best = threshold;
    }
  }
  (*report)["flying_pixels"] = {{"tried", tried}, {"chosen_m2", best}};
  return best;
}

struct PrismData {
  Eigen::MatrixXd X;                // layered features, one row per candidate prism
  std::vector<int> labels;          // 1: a person's box centre within kMatchRadius_m
  std::vector<double> first_layer;  // the first layer's score
};

// The candidate prisms of one split's frames through the first layer of `segments`.
PrismData SplitPrisms(const std::vector<SplitRangeFrame>& frames, Split which,
                      const detector::SegmentClassifier& segments,
                      const detector::RangeDetectorConfig& config) {
  std::vector<Eigen::VectorXd> rows;
  PrismData out;
  for (const SplitRangeFrame& f : frames) {
    if (f.split != which) continue;
    const detector::RangeDetector detector(config, segments, std::nullopt, f.data.tof,
                                           f.data.thermal, f.X_FR);
    const detector::RangeFrameResult r = detector.Run(
        f.data.points_C, f.data.time_s, f.data.thermal ? &f.data.thermal_frame : nullptr);
    for (const detector::Prism& p : r.candidates) {
      bool match = false;
      for (const RangePersonTruth& person : f.data.people) {
        match =
            match || ((f.X_FR * person.position_R).head<2>() - p.centre_V).norm() <= kMatchRadius_m;
      }
      rows.push_back(p.features);
      out.labels.push_back(match ? 1 : 0);
      out.first_layer.push_back(p.score);
    }
  }
  out.X = Eigen::MatrixXd(rows.size(), rows.empty() ? 0 : rows[0].size());
  for (std::size_t i = 0; i < rows.size(); ++i) out.X.row(static_cast<Eigen::Index>(i)) = rows[i];
  return out;
}

// Step 3: the second layer on the validation frames' prisms, against the first on the test's.
nlohmann::json TrainSecondLayer(const std::vector<SplitRangeFrame>& frames,
                                const detector::SegmentClassifier& segments,
                                const RangeTrainingOptions& o) {
  const PrismData validation = SplitPrisms(frames, Split::kValidation, segments, o.detector);
  const PrismData test = SplitPrisms(frames, Split::kTest, segments, o.detector);
  nlohmann::json out = {
      {"validation_prisms", validation.labels.size()},
      {"validation_positives", std::count(validation.labels.begin(), validation.labels.end(), 1)},
      {"test_prisms", test.labels.size()},
      {"test_positives", std::count(test.labels.begin(), test.labels.end(), 1)},
      {"first_layer_test_auc", AucOrNull(test.first_layer, test.labels)}};
  const int positives =
      static_cast<int>(std::count(validation.labels.begin(), validation.labels.end(), 1));
  if (positives == 0 || positives == static_cast<int>(validation.labels.size())) return out;
  const Eigen::VectorXi y =
      Eigen::Map<const Eigen::VectorXi>(validation.labels.data(), validation.labels.size());
  for (const detector::PrismFeatureSet set :
       {detector::PrismFeatureSet::kPaper, detector::PrismFeatureSet::kLayered}) {
    const detector::PrismClassifier c =
        detector::TrainPrismClassifier(validation.X, y, set, o.logistic);
    std::vector<double> scores;
    for (Eigen::Index i = 0; i < test.X.rows(); ++i)
      scores.push_back(c.Score(test.X.row(i).transpose()));
    const std::string name = detector::PrismFeatureSetName(set);
    out[name + "_test_auc"] = AucOrNull(scores, test.labels);
    detector::RangeSettings files;
    files.second_layer = name;
    c.Save(files.PrismModelPath(o.models_dir, segments.feature_set()));
  }
  return out;
}

}  // namespace

nlohmann::json TrainRangeDetector(const RangeTrainingOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<SplitRangeFrame> frames =
      LoadSplitRangeFrames(o.data_dirs, o.tof_sensor, o.thermal_sensor, o.progress);
  fs::create_directories(o.models_dir);
  nlohmann::json report;
  int counts[3] = {0, 0, 0};
  for (const SplitRangeFrame& f : frames) ++counts[static_cast<int>(f.split)];
  report["frames"] = {{"train", counts[0]}, {"validation", counts[1]}, {"test", counts[2]}};
  report["band_edges_m"] = o.band_edges_m;
  report["match_radius_m"] = kMatchRadius_m;

  detector::FlyingPixelConfig flying;
  flying.max_z_variance_m2 = ChooseFlyingPixelThreshold(frames, o, &report);
  const detector::RangeDetectorConfig& config = o.detector;

  std::vector<RangeFeatureSet> sets = {RangeFeatureSet::kShape};
  if (AllHaveThermal(frames)) sets.push_back(RangeFeatureSet::kShapeAndInfrared);
  for (const RangeFeatureSet set : sets) {
    const std::vector<LabelledSegment> train =
        SplitSegments(frames, Split::kTrain, set, flying, config.segments);
    const std::vector<LabelledSegment> validation =
        SplitSegments(frames, Split::kValidation, set, flying, config.segments);
    const std::vector<LabelledSegment> test =
        SplitSegments(frames, Split::kTest, set, flying, config.segments);
    if (Positives(train) == 0 || Positives(train) == static_cast<int>(train.size())) {
      throw core::Error(o.data_dirs.front() +
                        ": the training worlds hold no segments of both classes (people and "
                        "background) to train the range detector on");
    }
    detector::SegmentClassifier c =
        detector::TrainSegmentClassifier(train, set, o.band_edges_m, o.logistic);
    c.set_flying_pixel_max_z_variance_m2(flying.max_z_variance_m2);
    c.Save(detector::RangeSettings{}.SegmentModelPath(o.models_dir, set));
    report["segments"][detector::RangeFeatureSetName(set)] = {
        {"train", train.size()},
        {"train_positives", Positives(train)},
        {"test", test.size()},
        {"test_positives", Positives(test)},
        {"test_auc", SegmentAuc(c, test)},
        {"svm_vs_logistic", SvmVersusLogistic(train, validation, test, o)},
        {"second_layer", TrainSecondLayer(frames, c, o)}};
  }
  report["seconds"] = core::SecondsSince(start);
  io::WriteFileAtomic((fs::path(o.models_dir) / "range_training.json").string(),
                      report.dump(2) + "\n");
  return report;
}

}  // namespace tofir::eval
