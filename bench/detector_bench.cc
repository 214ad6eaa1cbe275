// Thermal detector benchmarks (docs/architecture.md), one core: the folded PCA + MLP
// forward pass against cv::PCA::project + cv::ml::ANN_MLP::predict on the same network and
// inputs, classifications/s of each of the four classifiers, and a 320 x 240 frame through window
// segmentation + MLP classification of every ROI; and the range detector (docs/range_detector.md)
// on an SR4000-sized frame, first layer and second layer, with shape and with shape+IR
// features, frames/s on one core next to the thermal frame's.
// Inputs are the analytic people and objects of tests/detector/thermal/synthetic_thermal.h and
// the analytic range scene of tests/detector/range/analytic_range_scene.h.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <map>
#include <memory>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>
#include <string>

#include "detector/range/range_detector.h"
#include "detector/thermal/mlp_classifier.h"
#include "detector/thermal/thermal_classifier.h"
#include "detector/thermal/thermal_detector.h"
#include "tests/detector/range/analytic_range_scene.h"
#include "tests/detector/thermal/synthetic_thermal.h"

namespace tofir::detector {
namespace {

const MlpClassifier& Mlp() {
  static const MlpClassifier mlp = [] {
    cv::setNumThreads(1);
    MlpClassifier m;
    m.Train(testing::SyntheticRois(11, 360), testing::SyntheticRois(12, 160), 1);
    return m;
  }();
  return mlp;
}

const std::vector<RoiSample>& Rois() {
  static const std::vector<RoiSample> rois = testing::SyntheticRois(13, 256).rois;
  return rois;
}

void BM_PcaMlpTofir(benchmark::State& state) {
  const MlpClassifier& mlp = Mlp();
  const std::vector<RoiSample>& rois = Rois();
  double sum = 0;
  for (auto _ : state) {
    for (const RoiSample& roi : rois) sum += mlp.Score(roi);
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * rois.size());
}
BENCHMARK(BM_PcaMlpTofir);

void BM_PcaMlpOpenCv(benchmark::State& state) {
  cv::setNumThreads(1);
  const MlpClassifier& mlp = Mlp();
  const std::vector<RoiSample>& rois = Rois();
  for (auto _ : state) benchmark::DoNotOptimize(mlp.ScoreOpenCv(rois));
  state.SetItemsProcessed(state.iterations() * rois.size());
}
BENCHMARK(BM_PcaMlpOpenCv);

// Classifications/s of each classifier (the speed table, next to the paper's MATLAB
// figures: template 4830, Parzen 552, MLP 1227, SVM 1677), one core, trained on the same
// synthetic ROIs as Mlp(). Score() includes each classifier's own feature extraction.
void BM_Classify(benchmark::State& state, const std::string& name) {
  cv::setNumThreads(1);
  static std::map<std::string, std::unique_ptr<ThermalClassifier>> trained;
  std::unique_ptr<ThermalClassifier>& classifier = trained[name];
  if (classifier == nullptr) {
    classifier = MakeClassifier(name);
    classifier->Train(testing::SyntheticRois(11, 360), testing::SyntheticRois(12, 160), 1);
  }
  const LabelledRois rois = testing::SyntheticRois(13, 256);
  double sum = 0;
  for (auto _ : state) {
    for (const RoiSample& roi : rois.rois) sum += classifier->Score(roi);
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(rois.rois.size()));
}
BENCHMARK_CAPTURE(BM_Classify, template, std::string("template"));
BENCHMARK_CAPTURE(BM_Classify, parzen, std::string("parzen"));
BENCHMARK_CAPTURE(BM_Classify, mlp, std::string("mlp"));
BENCHMARK_CAPTURE(BM_Classify, svm, std::string("svm"));

// A noisy 320 x 240 tunnel frame (25 C rock, 50 mK noise) with three people.
cv::Mat Frame() {
  cv::Mat image = testing::RockFrame(320, 240, 25.0, 0.05, 5);
  testing::DrawPerson(&image, 60, 200, 120, 34, 31);
  testing::DrawPerson(&image, 170, 150, 50, 34, 30);
  testing::DrawPerson(&image, 260, 140, 30, 33, 30);
  return image;
}

void BM_ThermalFrameWindowMlp(benchmark::State& state) {
  cv::setNumThreads(1);
  auto mlp = std::make_unique<MlpClassifier>(Mlp());
  const ThermalDetector detector(SegmentationConfig{}, std::move(mlp));
  const cv::Mat image = Frame();
  for (auto _ : state) {
    benchmark::DoNotOptimize(detector.Detect(MakeIntensity(image, false, detector.config())));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ThermalFrameWindowMlp);

// The segmentation alone, and its first stage (window mask + opening).
void BM_ThermalFrameWindowSegmentation(benchmark::State& state) {
  cv::setNumThreads(1);
  const SegmentationConfig config;
  const cv::Mat image = Frame();
  for (auto _ : state)
    benchmark::DoNotOptimize(Segment(MakeIntensity(image, false, config), config));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ThermalFrameWindowSegmentation);

void BM_ThermalFrameWindowMask(benchmark::State& state) {
  cv::setNumThreads(1);
  const SegmentationConfig config;
  const cv::Mat image = Frame();
  for (auto _ : state) {
    benchmark::DoNotOptimize(ForegroundMask(MakeIntensity(image, false, config), config));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ThermalFrameWindowMask);

// The same first stages with OpenCV's labelling (connectedComponentsWithStats), for the ratio.
void BM_ThermalFrameWindowOpenCvComponents(benchmark::State& state) {
  cv::setNumThreads(1);
  const SegmentationConfig config;
  const cv::Mat image = Frame();
  cv::Mat labels, stats, centroids;
  for (auto _ : state) {
    const cv::Mat mask = ForegroundMask(MakeIntensity(image, false, config), config);
    benchmark::DoNotOptimize(cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ThermalFrameWindowOpenCvComponents);

// OpenCV's HOG people detector (Dalal-Triggs, default 64 x 128 people SVM) on the same frame
// mapped to 8 bits: the scale the thermal pipeline's frame rate is compared with.
void BM_HogPeopleDetector(benchmark::State& state) {
  cv::setNumThreads(1);
  cv::Mat eight;
  Frame().convertTo(eight, CV_8U, 20.0, -20.0 * 22.0);
  cv::HOGDescriptor hog;
  hog.setSVMDetector(cv::HOGDescriptor::getDefaultPeopleDetector());
  std::vector<cv::Rect> found;
  for (auto _ : state) {
    hog.detectMultiScale(eight, found);
    benchmark::DoNotOptimize(found.data());
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_HogPeopleDetector);

// The range detector on the analytic scene with the cylinder at 5 m: the classifier trained on
// the scene, the second layer a fixed logistic over the layered prism features (its cost does
// not depend on its weights), the IR features on a 320 x 240 thermal image through an identity
// registration.
enum class RangeBench { kShape, kShapeAndInfrared, kEveryPointCandidate };

// The shape model's bands in the shape+ir feature order with zero IR weights: the same segment
// probabilities (to rounding), so that the IR features' cost is what the shape+ir frame adds.
SegmentClassifier WithZeroInfraredWeights(const SegmentClassifier& shape) {
  const std::vector<std::string> from = SegmentFeatureNames(RangeFeatureSet::kShape);
  const std::vector<std::string> to = SegmentFeatureNames(RangeFeatureSet::kShapeAndInfrared);
  std::vector<SegmentClassifier::Band> bands;
  for (int b = 0; b < shape.band_count(); ++b) {
    const SegmentClassifier::Band& in = shape.band(b);
    SegmentClassifier::Band band;
    band.scaler.mean = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(to.size()));
    band.scaler.scale = Eigen::VectorXd::Ones(static_cast<Eigen::Index>(to.size()));
    band.model.weights = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(to.size()));
    band.model.bias = in.model.bias;
    for (std::size_t i = 0; i < from.size(); ++i) {
      const auto j = std::find(to.begin(), to.end(), from[i]) - to.begin();
      band.scaler.mean(j) = in.scaler.mean(static_cast<Eigen::Index>(i));
      band.scaler.scale(j) = in.scaler.scale(static_cast<Eigen::Index>(i));
      band.model.weights(j) = in.model.weights(static_cast<Eigen::Index>(i));
    }
    bands.push_back(band);
  }
  return SegmentClassifier(RangeFeatureSet::kShapeAndInfrared, shape.band_edges_m(), bands);
}

// kEveryPointCandidate: shape+ir with every weight and bias zero, so that every segment has
// probability 0.5 and every floor cell seeds a prism (244 prisms and 38 detections on this frame
// against 18 and 1): the prism stage's worst case.
SegmentClassifier EveryPointCandidate(const SegmentClassifier& shape) {
  std::vector<SegmentClassifier::Band> bands;
  const int dims = static_cast<int>(SegmentFeatureNames(RangeFeatureSet::kShapeAndInfrared).size());
  for (int b = 0; b < shape.band_count(); ++b) {
    SegmentClassifier::Band band;
    band.scaler.mean = Eigen::VectorXd::Zero(dims);
    band.scaler.scale = Eigen::VectorXd::Ones(dims);
    band.model.weights = Eigen::VectorXd::Zero(dims);
    bands.push_back(band);
  }
  return SegmentClassifier(RangeFeatureSet::kShapeAndInfrared, shape.band_edges_m(), bands);
}

void RangeFrame(benchmark::State& state, RangeBench which, bool second_layer) {
  const SegmentClassifier shape = testing::TrainOnCylinders();
  const SegmentClassifier segments = which == RangeBench::kShape ? shape
                                     : which == RangeBench::kShapeAndInfrared
                                         ? WithZeroInfraredWeights(shape)
                                         : EveryPointCandidate(shape);
  std::optional<PrismClassifier> prisms;
  if (second_layer) {
    PrismClassifier p;
    const int n = static_cast<int>(PrismFeatureNames(PrismFeatureSet::kLayered).size());
    p.scaler.mean = Eigen::VectorXd::Zero(n);
    p.scaler.scale = Eigen::VectorXd::Ones(n);
    p.model.weights = Eigen::VectorXd::Ones(n);
    prisms = p;
  }
  core::SensorCalibration thermal = testing::Camera();
  thermal.name = "thermal";
  core::ThermalFrame ir;
  ir.temperature_K = core::ImageF(320, 240, 1, 300.f);
  const RangeDetector detector(RangeDetectorConfig{}, segments, prisms, testing::Camera(), thermal,
                               testing::Mounting());
  const core::ImageF points = testing::Render(Eigen::Vector2d(5, 0)).points_C;
  for (auto _ : state) benchmark::DoNotOptimize(detector.Detect(points, 0.0, &ir));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK_CAPTURE(RangeFrame, shape_first_layer, RangeBench::kShape, false);
BENCHMARK_CAPTURE(RangeFrame, shape_second_layer, RangeBench::kShape, true);
BENCHMARK_CAPTURE(RangeFrame, shape_ir_second_layer, RangeBench::kShapeAndInfrared, true);
BENCHMARK_CAPTURE(RangeFrame, shape_ir_every_point_candidate, RangeBench::kEveryPointCandidate,
                  true);

}  // namespace
}  // namespace tofir::detector

BENCHMARK_MAIN();
