#include "detector/range/prism_classifier.h"

#include "core/error.h"
#include "detector/range/model_file.h"
#include "detector/thermal/thermal_classifier.h"

namespace tofir::detector {

namespace {

constexpr const char* kFormat = "tofir-range-prisms";
constexpr int kVersion = 1;

int Columns(PrismFeatureSet set) { return static_cast<int>(PrismFeatureNames(set).size()); }

}  // namespace

const char* PrismFeatureSetName(PrismFeatureSet set) {
  return set == PrismFeatureSet::kPaper ? "paper" : "layered";
}

double PrismClassifier::Score(const Eigen::VectorXd& features) const {
  const int n = Columns(set);
  TOFIR_CHECK(features.size() >= n);
  return model.Probability(scaler.Apply(Eigen::VectorXd(features.head(n))));
}

void PrismClassifier::Save(const std::string& path) const {
  cv::FileStorage fs = OpenModelForWriting(path, kFormat, kVersion);
  fs << "feature_set" << PrismFeatureSetName(set);
  fs << "mean" << ToRow(scaler.mean) << "scale" << ToRow(scaler.scale);
  fs << "weights" << ToRow(model.weights) << "bias" << model.bias;
  fs.release();
}

PrismClassifier PrismClassifier::Load(const std::string& path) {
  cv::FileStorage fs = OpenModelForReading(path, kFormat, kVersion, "prism model");
  PrismClassifier c;
  const std::string set = fs["feature_set"].isString() ? fs["feature_set"].string() : "";
  if (set != "paper" && set != "layered") {
    throw core::Error(path + ": key 'feature_set' must be paper | layered");
  }
  c.set = set == "paper" ? PrismFeatureSet::kPaper : PrismFeatureSet::kLayered;
  const int n = Columns(c.set);
  c.scaler.mean = ReadRow(fs.root(), "mean", path, n);
  c.scaler.scale = ReadScaleRow(fs.root(), "scale", path, n);
  c.model.weights = ReadRow(fs.root(), "weights", path, n);
  c.model.bias = ReadRealKey(fs.root(), "bias", path);
  return c;
}

PrismClassifier TrainPrismClassifier(const Eigen::MatrixXd& X, const Eigen::VectorXi& y,
                                     PrismFeatureSet set, const LogisticTraining& training) {
  const Eigen::MatrixXd columns = X.leftCols(Columns(set));
  PrismClassifier c;
  c.set = set;
  c.scaler = FeatureScaler::Fit(columns);
  c.model = TrainLogistic(c.scaler.Apply(columns), y, training).model;
  return c;
}

}  // namespace tofir::detector
