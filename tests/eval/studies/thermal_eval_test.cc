// The thermal detector's evaluation: ROC/AUC against scikit-learn, and train + eval-thermal end
// to end on a small rendered dataset (held-out worlds), with the errors for bad inputs.
#include "eval/studies/thermal_eval.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/rng.h"
#include "eval/dataset/dataset_writer.h"
#include "eval/metrics/roc.h"
#include "eval/studies/thermal_data.h"
#include "eval/studies/thermal_roi_export.h"
#include "eval/studies/thermal_scenes.h"
#include "eval/studies/thermal_training.h"
#include "tests/test_util.h"

namespace tofir::eval {
namespace {

namespace fs = std::filesystem;

// scikit-learn's roc_auc_score (or another metric of sklearn.metrics) of a "score,label" CSV
// (Debian's python3 with python3-sklearn).
double SklearnAuc(const fs::path& csv, const std::string& metric = "roc_auc_score") {
  const std::string command =
      std::string(TOFIR_PYTHON) + " -c \"import numpy as n,sys;from sklearn.metrics import " +
      metric +
      " as a;"
      "d=n.loadtxt(sys.argv[1],delimiter=',',skiprows=1);print(repr(a(d[:,1],d[:,0])))\" '" +
      csv.string() + "'";
  std::string output;
  EXPECT_EQ(testing::RunCommand(command, &output), 0) << output;
  return std::stod(output);
}

TEST(Roc, AucEqualsScikitLearnWithTies) {
  std::vector<double> scores;
  std::vector<int> labels;
  core::Rng rng(9, core::Stream::kDataset);
  std::string csv = "score,label\n";
  for (int i = 0; i < 500; ++i) {
    const int label = rng.Uniform() < 0.3;
    // Rounded scores: many ties, within and across classes.
    const double s = std::round((rng.Normal() + 1.2 * label) * 8) / 8;
    scores.push_back(s);
    labels.push_back(label);
    char line[64];
    std::snprintf(line, sizeof(line), "%.17g,%d\n", s, label);
    csv += line;
  }
  const fs::path dir = testing::TempDir("roc_auc");
  std::ofstream(dir / "scores.csv") << csv;
  const RocCurve curve = ComputeRoc(scores, labels);
  EXPECT_NEAR(Auc(curve), SklearnAuc(dir / "scores.csv"), 1e-9);
  EXPECT_NEAR(AveragePrecision(curve), SklearnAuc(dir / "scores.csv", "average_precision_score"),
              1e-9);
  EXPECT_EQ(curve.points.front().tpr, 0.0);
  EXPECT_EQ(curve.points.back().tpr, 1.0);
  EXPECT_EQ(curve.points.back().fpr, 1.0);
  EXPECT_LE(TprAtFpr(curve, 0.01), TprAtFpr(curve, 0.05));
  EXPECT_THROW(ComputeRoc({1, 2}, {1, 1}), core::Error);
}

TEST(Roc, MaxTprStopsAtTheScoreFloor) {
  // Two of four positives sit at the floor (Parzen score 0): at most half can be accepted.
  EXPECT_DOUBLE_EQ(MaxTpr({0.0, 0.0, 0.4, 0.9, 0.0}, {1, 1, 1, 1, 0}, 0.0), 0.5);
}

TEST(ThermalEval, DatasetWithoutThermalFramesIsAClearError) {
  const fs::path dir = testing::TempDir("no_thermal");
  fs::create_directories(dir / "frames" / "000000");
  std::ofstream(dir / "frames" / "000000" / "labels.json") << R"({"frame": 0, "people": []})";
  try {
    TrainThermalModels(dir.string(), (dir / "models").string(), 1);
    ADD_FAILURE() << "no error";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("no thermal frames"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(dir.string()), std::string::npos) << e.what();
  }
  EXPECT_THROW(TrainThermalModels((dir / "missing").string(), (dir / "m").string(), 1),
               core::Error);
  EXPECT_THROW(LoadThermalModels((dir / "missing").string()), core::Error);
}

TEST(ThermalEval, DatasetFoldersSplitByHeldOutWorldSeeds) {
  // `tofir dataset` output: one scenario name for every frame, worlds told apart only by the
  // manifest's world seeds. Eight world seeds over the small analytic scene, thermal only.
  const fs::path dir = testing::TempDir("thermal_world_seeds");
  std::ofstream(dir / "spec.yaml") << "base: " << TOFIR_SOURCE_DIR
                                   << "/tests/data/dataset/small.yaml\n"
                                      "seed: 5\n"
                                      "world_seeds: {first: 1, count: 8}\n"
                                      "world:\n"
                                      "  air_temperature_c: {uniform: [18, 26]}\n"
                                      "people:\n"
                                      "  count: {int_uniform: [1, 2]}\n"
                                      "  ahead_m: {uniform: [2.5, 5]}\n"
                                      "  lateral_m: {uniform: [-1.5, 1.5]}\n";
  DatasetOptions options;
  options.source = (dir / "spec.yaml").string();
  options.frames = 24;
  options.out = (dir / "data").string();
  options.sensors = {"thermal"};
  options.threads = 2;
  options.progress = nullptr;
  WriteDataset(options);

  std::vector<std::string> dirs, worlds;
  std::vector<Split> split;
  ReadSplit((dir / "data").string(), &dirs, &split, &worlds);
  ASSERT_EQ(dirs.size(), 24u);
  nlohmann::json manifest;
  std::ifstream(dir / "data" / "manifest.json") >> manifest;
  std::map<int64_t, std::set<Split>> by_seed;
  std::set<std::string> names;
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    const ThermalFrameData frame = LoadThermalFrame(dirs[i], false);
    names.insert(frame.scenario);
    const int64_t seed = manifest["frames"][i]["world_seed"].get<int64_t>();
    EXPECT_EQ(manifest["frames"][i]["dir"].get<std::string>(),
              "frames/" + fs::path(dirs[i]).filename().string());
    EXPECT_EQ(worlds[i], frame.scenario + "#" + std::to_string(seed));
    by_seed[seed].insert(split[i]);
  }
  EXPECT_EQ(names.size(), 1u);  // the split by scenario name alone would see one world
  ASSERT_GE(by_seed.size(), 4u);
  std::set<Split> used;
  for (const auto& [seed, splits] : by_seed) {
    EXPECT_EQ(splits.size(), 1u) << "world seed " << seed << " is in several splits";
    used.insert(*splits.begin());
  }
  EXPECT_EQ(used, (std::set<Split>{Split::kTrain, Split::kValidation, Split::kTest}));

  // Without the manifest the frames fall back to the scenario-name split (one world).
  fs::remove(dir / "data" / "manifest.json");
  std::vector<Split> fallback;
  ReadSplit((dir / "data").string(), &dirs, &fallback, &worlds);
  for (const std::string& w : worlds) EXPECT_EQ(w, *names.begin());
  // A manifest that does not list a frame is a clear error.
  std::ofstream(dir / "data" / "manifest.json") << R"({"frames": []})";
  try {
    ReadSplit((dir / "data").string(), &dirs, &fallback);
    ADD_FAILURE() << "no error";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("manifest.json"), std::string::npos) << e.what();
  }
}

TEST(ThermalEval, TrainAndEvaluateOnRenderedScenes) {
  const fs::path dir = testing::TempDir("thermal_e2e");
  const int frames = WriteThermalSceneDataset((dir / "data").string(), 6, 5, 1, 2);
  ASSERT_EQ(frames, 30);
  TrainThermalModels((dir / "data").string(), (dir / "models").string(), 1);
  ThermalEvalOptions options;
  options.data_dirs = {(dir / "data").string()};
  options.models_dir = (dir / "models").string();
  options.out_dir = (dir / "report").string();
  options.stress_frames = 0;
  EvalThermal(options);
  ASSERT_TRUE(fs::exists(dir / "report" / "report.html"));
  nlohmann::json summary;
  std::ifstream(dir / "report" / "summary.json") >> summary;
  for (const char* name : {"template", "parzen", "mlp", "svm"}) {
    const double auc = summary["classifiers"][name]["auc"].get<double>();
    EXPECT_NEAR(auc, SklearnAuc(dir / "report" / (std::string("scores_") + name + ".csv")), 1e-9)
        << name;
    // Held-out worlds (rendered scenes the models never saw): every classifier, the mean
    // template included, far above chance (0.5). Here 0.82 (SVM) to 0.99 (Parzen).
    EXPECT_GT(auc, 0.7) << name;
    std::printf("%s: AUC %.4f\n", name, auc);
  }
  // training.json holds each classifier's validation AUC.
  nlohmann::json training;
  std::ifstream(dir / "models" / "training.json") >> training;
  for (const char* name : {"template", "parzen", "mlp", "svm"}) {
    const double auc = training["validation_auc"][name].get<double>();
    EXPECT_GT(auc, 0.5) << name;
    EXPECT_LE(auc, 1.0) << name;
  }
  // --all-frames scores the ROIs of every frame: the training, validation and test ROIs.
  const auto rows = [](const fs::path& csv) {
    std::ifstream in(csv);
    int n = -1;  // the header
    for (std::string line; std::getline(in, line);) ++n;
    return n;
  };
  int all = rows(dir / "report" / "scores_template.csv");
  for (const char* set : {"train_rois", "validation_rois"}) {
    for (const auto& [category, count] : training[set].items()) all += count.get<int>();
  }
  options.out_dir = (dir / "report_all").string();
  options.all_frames = true;
  EvalThermal(options);
  EXPECT_EQ(rows(dir / "report_all" / "scores_template.csv"), all);
  // The ROI table (tofir export-rois) holds exactly the ROIs train and eval-thermal saw, per split
  // and category; Python's csv module reads it (17 columns, then the 960 values of a peak-divided
  // patch whose largest value is 1).
  const fs::path table = dir / "rois.csv";
  EXPECT_EQ(ExportThermalRois({(dir / "data").string()}, table.string()), all);
  const std::string check =
      std::string(TOFIR_PYTHON) +
      " -c \"import csv,sys,json,collections;r=list(csv.DictReader(open(sys.argv[1])));"
      "c=collections.Counter((x['split'],x['category']) for x in r);"
      "assert all(len(x)==977 for x in r);"
      "assert all(max(float(x['p%d'%i]) for i in range(960)) in (0.0,1.0) for x in r);"
      "assert all(int(x['label'])==(x['category']=='single person') for x in r);"
      "t=json.load(open(sys.argv[2]));"
      "assert all(c[('train',k)]==v for k,v in t['train_rois'].items()),c;"
      "assert all(c[('validation',k)]==v for k,v in t['validation_rois'].items()),c;"
      "print(len(r))\" '" +
      table.string() + "' '" + (dir / "models" / "training.json").string() + "'";
  std::string output;
  ASSERT_EQ(testing::RunCommand(check, &output), 0) << output;
  EXPECT_EQ(std::stoi(output), all);
  // Same data and seed: identical model files.
  TrainThermalModels((dir / "data").string(), (dir / "models2").string(), 1);
  for (const char* name : {"template", "parzen", "mlp", "svm"}) {
    std::ifstream a(dir / "models" / (std::string(name) + detector::kModelFileSuffix));
    std::ifstream b(dir / "models2" / (std::string(name) + detector::kModelFileSuffix));
    const std::string sa((std::istreambuf_iterator<char>(a)), {});
    const std::string sb((std::istreambuf_iterator<char>(b)), {});
    EXPECT_EQ(sa, sb) << name;
  }
}

}  // namespace
}  // namespace tofir::eval
