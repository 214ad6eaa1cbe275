#include "detector/range/segment_classifier.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "detector/range/model_file.h"
#include "detector/thermal/thermal_classifier.h"

namespace tofir::detector {

namespace {

constexpr const char* kFormat = "tofir-range-classifier";
constexpr int kVersion = 1;

SegmentClassifier::Band PriorBand(int positives, int negatives, int dims) {
  SegmentClassifier::Band band;
  band.scaler.mean = Eigen::VectorXd::Zero(dims);
  band.scaler.scale = Eigen::VectorXd::Ones(dims);
  band.model.weights = Eigen::VectorXd::Zero(dims);
  band.model.bias = std::log((positives + 1.0) / (negatives + 1.0));
  return band;
}

}  // namespace

const char* RangeFeatureSetName(RangeFeatureSet set) {
  return set == RangeFeatureSet::kShape ? "shape" : "shape+ir";
}

RangeFeatureSet ParseRangeFeatureSet(const std::string& name) {
  if (name == "shape") return RangeFeatureSet::kShape;
  if (name == "shape+ir") return RangeFeatureSet::kShapeAndInfrared;
  throw core::Error("range feature set must be shape | shape+ir, got '" + name + "'");
}

SegmentClassifier::SegmentClassifier(RangeFeatureSet set, std::vector<double> band_edges_m,
                                     std::vector<Band> bands)
    : set_(set), edges_(std::move(band_edges_m)), bands_(std::move(bands)) {
  TOFIR_CHECK(std::is_sorted(edges_.begin(), edges_.end()));
  TOFIR_CHECK(bands_.size() == edges_.size() + 1);
}

int SegmentClassifier::BandOf(double height_m) const {
  return static_cast<int>(std::upper_bound(edges_.begin(), edges_.end(), height_m) -
                          edges_.begin());
}

double SegmentClassifier::Probability(const Eigen::VectorXd& features, double height_m) const {
  const Band& band = bands_[BandOf(height_m)];
  return band.model.Probability(band.scaler.Apply(features));
}

void SegmentClassifier::Save(const std::string& path) const {
  cv::FileStorage fs = OpenModelForWriting(path, kFormat, kVersion);
  fs << "feature_set" << RangeFeatureSetName(set_);
  fs << "flying_pixel_max_z_variance_m2" << flying_m2_;
  fs << "band_edges_m" << edges_;
  fs << "bands"
     << "[";
  for (const Band& b : bands_) {
    fs << "{"
       << "mean" << ToRow(b.scaler.mean) << "scale" << ToRow(b.scaler.scale) << "weights"
       << ToRow(b.model.weights) << "bias" << b.model.bias << "}";
  }
  fs << "]";
  fs.release();
}

SegmentClassifier SegmentClassifier::Load(const std::string& path) {
  cv::FileStorage fs = OpenModelForReading(path, kFormat, kVersion, "range model");
  if (!fs["feature_set"].isString()) throw core::Error(path + ": key 'feature_set' missing");
  const RangeFeatureSet set = ParseRangeFeatureSet(fs["feature_set"].string());
  std::vector<double> edges;
  fs["band_edges_m"] >> edges;
  const int dims = static_cast<int>(SegmentFeatureNames(set).size());
  std::vector<Band> bands;
  for (const cv::FileNode& node : fs["bands"]) {
    Band b;
    b.scaler.mean = ReadRow(node, "mean", path, dims);
    b.scaler.scale = ReadScaleRow(node, "scale", path, dims);
    b.model.weights = ReadRow(node, "weights", path, dims);
    b.model.bias = ReadRealKey(node, "bias", path);
    bands.push_back(b);
  }
  if (!std::is_sorted(edges.begin(), edges.end()) || bands.size() != edges.size() + 1) {
    throw core::Error(path + ": key 'bands' must hold one band more than 'band_edges_m' (" +
                      std::to_string(edges.size()) + " ascending edges)");
  }
  SegmentClassifier c(set, edges, bands);
  const double flying_m2 = ReadRealKey(fs.root(), "flying_pixel_max_z_variance_m2", path);
  if (!(flying_m2 > 0) || !std::isfinite(flying_m2)) {
    throw core::Error(path + ": key 'flying_pixel_max_z_variance_m2' must be a number > 0");
  }
  c.set_flying_pixel_max_z_variance_m2(flying_m2);
  return c;
}

SegmentClassifier TrainSegmentClassifier(const std::vector<LabelledSegment>& segments,
                                         RangeFeatureSet set,
                                         const std::vector<double>& band_edges_m,
                                         const LogisticTraining& training) {
  const int dims = static_cast<int>(SegmentFeatureNames(set).size());
  const SegmentClassifier banding(set, band_edges_m,
                                  std::vector<SegmentClassifier::Band>(band_edges_m.size() + 1));
  std::vector<std::vector<const LabelledSegment*>> per_band(banding.band_count());
  for (const LabelledSegment& s : segments) {
    TOFIR_CHECK(s.features.size() == dims);
    per_band[banding.BandOf(s.height_m)].push_back(&s);
  }
  std::vector<SegmentClassifier::Band> bands;
  for (const std::vector<const LabelledSegment*>& members : per_band) {
    int positives = 0;
    for (const LabelledSegment* s : members) positives += s->label;
    const int negatives = static_cast<int>(members.size()) - positives;
    if (positives == 0 || negatives == 0) {
      bands.push_back(PriorBand(positives, negatives, dims));
      continue;
    }
    Eigen::MatrixXd X(members.size(), dims);
    Eigen::VectorXi y(members.size());
    for (std::size_t i = 0; i < members.size(); ++i) {
      X.row(static_cast<Eigen::Index>(i)) = members[i]->features.transpose();
      y(static_cast<Eigen::Index>(i)) = members[i]->label;
    }
    SegmentClassifier::Band band;
    band.scaler = FeatureScaler::Fit(X);
    band.model = TrainLogistic(band.scaler.Apply(X), y, training).model;
    bands.push_back(band);
  }
  return SegmentClassifier(set, band_edges_m, bands);
}

}  // namespace tofir::detector
