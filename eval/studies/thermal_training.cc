#include "eval/studies/thermal_training.h"

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>

#include "core/error.h"
#include "detector/thermal/thermal_roi.h"
#include "detector/thermal/validation.h"
#include "io/atomic_file.h"

namespace tofir::eval {
namespace fs = std::filesystem;

int RoiSet::Count(RoiCategory c) const {
  int n = 0;
  for (RoiCategory x : categories) n += x == c;
  return n;
}

void ReadSplit(const std::vector<std::string>& data_dirs, std::vector<std::string>* dirs,
               std::vector<Split>* split, std::vector<std::string>* worlds) {
  ReadDatasetSplit(data_dirs, ListThermalFrames, dirs, split, worlds);
}

std::string JoinDataDirs(const std::vector<std::string>& data_dirs) {
  std::string s;
  for (const std::string& d : data_dirs) s += (s.empty() ? "" : " + ") + d;
  return s;
}

RoiSet CollectRois(const std::vector<std::string>& dirs, const std::vector<Split>& split,
                   Split which, const detector::SegmentationConfig& config) {
  RoiSet set;
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    if (split[i] != which) continue;
    const ThermalFrameData frame = LoadThermalFrame(dirs[i]);
    const detector::ThermalIntensity intensity =
        detector::MakeIntensity(frame.image, frame.relative, config);
    for (const detector::Roi& roi : detector::Segment(intensity, config)) {
      const RoiTruth truth = LabelRoi(frame, roi);
      set.rois.rois.push_back(detector::MakeRoiSample(intensity, roi));
      set.rois.labels.push_back(truth.category == RoiCategory::kSinglePerson ? 1 : 0);
      set.categories.push_back(truth.category);
      set.frames.push_back(static_cast<int>(i));
    }
  }
  return set;
}

namespace {

nlohmann::json CategoryCounts(const RoiSet& set) {
  nlohmann::json j;
  for (int c = 0; c < kRoiCategoryCount; ++c) {
    j[RoiCategoryName(static_cast<RoiCategory>(c))] = set.Count(static_cast<RoiCategory>(c));
  }
  return j;
}

// The ROIs and their mirror images (docs/detector.md "Mirror images").
detector::LabelledRois WithMirrorImages(const detector::LabelledRois& rois) {
  detector::LabelledRois out = rois;
  for (std::size_t i = 0; i < rois.rois.size(); ++i) {
    out.rois.push_back(detector::MirrorImage(rois.rois[i]));
    out.labels.push_back(rois.labels[i]);
  }
  return out;
}

void RequireBothClasses(const RoiSet& set, const std::string& data_dir, const char* what) {
  const int pos = set.rois.positives();
  const int n = static_cast<int>(set.rois.rois.size());
  if (pos == 0 || pos == n) {
    throw core::Error(data_dir + ": the " + what + " frames give " + std::to_string(pos) +
                      " single-person ROIs and " + std::to_string(n - pos) +
                      " others; training needs both (more frames?)");
  }
}

}  // namespace

std::string TrainThermalModels(const std::vector<std::string>& data_dirs,
                               const std::string& models_dir, uint64_t seed) {
  std::vector<std::string> dirs;
  std::vector<Split> split;
  ReadSplit(data_dirs, &dirs, &split);
  const std::string data_dir = JoinDataDirs(data_dirs);
  const detector::SegmentationConfig config;
  const RoiSet train = CollectRois(dirs, split, Split::kTrain, config);
  const RoiSet validation = CollectRois(dirs, split, Split::kValidation, config);
  RequireBothClasses(train, data_dir, "training");
  RequireBothClasses(validation, data_dir, "validation");

  fs::create_directories(models_dir);
  // OpenCV's own threads could reorder floating-point sums: train on one.
  const int threads = cv::getNumThreads();
  cv::setNumThreads(1);
  nlohmann::json summary;
  summary["dataset"] =
      data_dirs.size() == 1 ? nlohmann::json(data_dirs[0]) : nlohmann::json(data_dirs);
  summary["seed"] = seed;
  summary["frames"] = {{"train", 0}, {"validation", 0}, {"test", 0}};
  for (Split s : split)
    summary["frames"][SplitName(s)] = summary["frames"][SplitName(s)].get<int>() + 1;
  summary["train_rois"] = CategoryCounts(train);
  summary["validation_rois"] = CategoryCounts(validation);
  std::string text = "trained on " + std::to_string(train.rois.rois.size()) + " ROIs (" +
                     std::to_string(train.rois.positives()) + " single people), validated on " +
                     std::to_string(validation.rois.rois.size()) + ":";
  const detector::LabelledRois mirrored = WithMirrorImages(train.rois);
  try {
    for (const std::string& name : detector::ClassifierNames()) {
      std::unique_ptr<detector::ThermalClassifier> c = detector::MakeClassifier(name);
      c->Train(c->MirrorInvariant() ? train.rois : mirrored, validation.rois, seed);
      std::vector<double> scores;
      for (const detector::RoiSample& roi : validation.rois.rois) scores.push_back(c->Score(roi));
      summary["validation_auc"][name] = detector::RankAuc(scores, validation.rois.labels);
      const std::string path =
          (fs::path(models_dir) / (name + detector::kModelFileSuffix)).string();
      detector::SaveClassifier(*c, path);
      text += " " + path;
    }
  } catch (...) {
    cv::setNumThreads(threads);
    throw;
  }
  cv::setNumThreads(threads);
  io::WriteFileAtomic((fs::path(models_dir) / "training.json").string(), summary.dump(2) + "\n");
  return text;
}

std::vector<std::unique_ptr<detector::ThermalClassifier>> LoadThermalModels(
    const std::string& models_dir) {
  if (!fs::is_directory(models_dir)) throw core::Error(models_dir + ": models folder not found");
  std::vector<std::unique_ptr<detector::ThermalClassifier>> models;
  for (const std::string& name : detector::ClassifierNames()) {
    const std::string path = (fs::path(models_dir) / (name + detector::kModelFileSuffix)).string();
    if (!fs::exists(path)) throw core::Error(path + ": model file missing (run tofir train)");
    models.push_back(detector::LoadClassifier(path));
    if (models.back()->Name() != name) {
      throw core::Error(path + ": key 'type' is '" + models.back()->Name() + "', expected '" +
                        name + "'");
    }
  }
  return models;
}

}  // namespace tofir::eval
