#include "detector/range/range_detector.h"

#include <filesystem>

#include "core/error.h"

namespace tofir::detector {

namespace {

// The probability-weighted mean of a prism's points (rig frame; unweighted when every point is
// at probability 0) and their weighted spread, with floor_sigma_m added in quadrature per axis.
void WeightedStatistics(const Prism& prism, const ScoredPoints& points, double floor_sigma_m,
                        core::Vec3* mean, core::Mat3* covariance) {
  double total = 0;
  for (int i : prism.points) total += points.probability[i];
  const auto weight = [&](int i) {
    return total > 0 ? points.probability[i] / total : 1.0 / prism.points.size();
  };
  *mean = core::Vec3::Zero();
  for (int i : prism.points) *mean += weight(i) * points.points_R[i];
  *covariance = floor_sigma_m * floor_sigma_m * core::Mat3::Identity();
  for (int i : prism.points) {
    const core::Vec3 d = points.points_R[i] - *mean;
    *covariance += weight(i) * d * d.transpose();
  }
}

}  // namespace

const std::vector<std::string>& RangeSettings::SecondLayerNames() {
  static const std::vector<std::string> names = {"none", "paper", "layered"};
  return names;
}

namespace {

const char* ModelSuffix(RangeFeatureSet set) {
  return set == RangeFeatureSet::kShape ? "shape" : "shape_ir";
}

}  // namespace

std::string RangeSettings::ModelsFolder(const std::string& models_dir,
                                        const std::string& depth_sensor_type) {
  if (depth_sensor_type == "tof") return models_dir;
  return (std::filesystem::path(models_dir) / depth_sensor_type).string();
}

std::string RangeSettings::SegmentModelPath(const std::string& models_dir,
                                            RangeFeatureSet set) const {
  return (std::filesystem::path(models_dir) /
          (std::string("range_") + ModelSuffix(set) + ".yml.gz"))
      .string();
}

std::string RangeSettings::PrismModelPath(const std::string& models_dir,
                                          RangeFeatureSet set) const {
  return (std::filesystem::path(models_dir) /
          ("range_prisms_" + second_layer + "_" + ModelSuffix(set) + ".yml.gz"))
      .string();
}

RangeModels RangeSettings::Load(const std::string& models_dir, RangeFeatureSet set) const {
  RangeModels m{SegmentClassifier::Load(SegmentModelPath(models_dir, set)), std::nullopt};
  if (m.segments.feature_set() != set) {
    throw core::Error(SegmentModelPath(models_dir, set) + ": holds a " +
                      RangeFeatureSetName(m.segments.feature_set()) + " model, not " +
                      RangeFeatureSetName(set));
  }
  if (second_layer != "none") m.prisms = PrismClassifier::Load(PrismModelPath(models_dir, set));
  return m;
}

RangeDetector::RangeDetector(RangeDetectorConfig config, SegmentClassifier segments,
                             std::optional<PrismClassifier> second_layer,
                             core::SensorCalibration tof,
                             std::optional<core::SensorCalibration> thermal, core::Transform X_VR)
    : config_(config),
      classifier_(std::move(segments)),
      second_layer_(std::move(second_layer)),
      tof_(std::move(tof)),
      thermal_(std::move(thermal)),
      X_VR_(X_VR) {
  if (classifier_.feature_set() == RangeFeatureSet::kShapeAndInfrared && !thermal_) {
    throw core::Error("the range detector's shape+ir model needs a thermal camera on the rig");
  }
}

RangeFrameResult RangeDetector::Run(const core::ImageF& points_C, double time_s,
                                    const core::ThermalFrame* thermal) const {
  RangeFrameResult r;
  Run(points_C, time_s, thermal, &r);
  return r;
}

std::vector<Detection> RangeDetector::Detect(const core::ImageF& points_C, double time_s,
                                             const core::ThermalFrame* thermal) const {
  // Fresh buffers for every frame cost the kernel's page faults of a megabyte of points (a
  // fifth of a frame's time); a thread's frames share one result instead.
  thread_local RangeFrameResult frame;
  Run(points_C, time_s, thermal, &frame);
  return frame.detections;
}

void RangeDetector::Run(const core::ImageF& points_C, double time_s,
                        const core::ThermalFrame* thermal, RangeFrameResult* result) const {
  RangeFrameResult& r = *result;
  r.heights_m.clear();
  r.probabilities.clear();
  r.detections.clear();
  FlyingPixelConfig flying;
  flying.max_z_variance_m2 = classifier_.flying_pixel_max_z_variance_m2();
  const core::ImageU8 kept = KeptPixels(points_C, flying);
  r.segments = ScanSegments(points_C, kept, config_.segments);
  // Without a thermal frame yet every point lies outside the (empty) image: no coverage.
  // A thread's frames share the thermal image's and the samples' buffers (fresh pages for each
  // frame's were a tenth of its infrared cost).
  thread_local InfraredImage infrared;
  thread_local core::ImageF infrared_samples;
  const bool with_ir = classifier_.feature_set() == RangeFeatureSet::kShapeAndInfrared;
  if (with_ir) {
    if (thermal != nullptr) {
      InfraredImage::FromFrame(*thermal, tof_, *thermal_, &infrared);
    } else {
      infrared = InfraredImage{};
    }
    InfraredSamples(points_C, infrared, &infrared_samples);
  }
  const core::Transform X_VC = X_VR_ * tof_.X_RS;
  // Resized rather than cleared: the feature vectors of a reused result keep their storage.
  r.features.resize(r.segments.size());
  for (std::size_t i = 0; i < r.segments.size(); ++i) {
    const ScanSegment& s = r.segments[i];
    r.heights_m.push_back((X_VC * SegmentCentroid(points_C, s)).z());
    SegmentFeatures(points_C, s, classifier_.feature_set(), &infrared, infrared_samples,
                    &r.features[i]);
    r.probabilities.push_back(classifier_.Probability(r.features[i], r.heights_m.back()));
  }
  const core::ImageF map =
      PointProbabilities(points_C.width(), points_C.height(), r.segments, r.probabilities);
  ScorePoints(points_C, map, tof_.X_RS, X_VR_, &r.points);
  r.candidates = CandidatePrisms(r.points, config_.prisms,
                                 second_layer_ ? second_layer_->set : PrismFeatureSet::kLayered);
  for (Prism& p : r.candidates) {
    p.score = second_layer_ ? second_layer_->Score(p.features) : MeanProbability(p, r.points);
  }
  r.prisms = SuppressNonMaxima(r.candidates, config_.prisms);
  for (const Prism& p : r.prisms) {
    if (p.score < config_.prisms.min_score) continue;
    Detection d;
    WeightedStatistics(p, r.points, config_.floor_sigma_m, &d.position_R, &d.covariance_R);
    d.score = p.score;
    d.sources = {tof_.name};
    d.exposure_times_s = {time_s};
    if (with_ir && thermal != nullptr) {
      d.sources.push_back(thermal_->name);
      d.exposure_times_s.push_back(thermal->time_s);
    }
    r.detections.push_back(d);
  }
}

}  // namespace tofir::detector
