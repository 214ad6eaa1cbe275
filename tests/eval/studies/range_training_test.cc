// tofir train-range and eval-detector end to end on a small rendered dataset: 20 frames of the
// test spec's four tunnel worlds (ToF and thermal), split by world; the models it writes
// load and rank the held-out world's segments well above chance, and the evaluation scores every
// detector on the test worlds (one render for both: it is the slow part).
#include "eval/studies/range_training.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/paths.h"
#include "detector/range/prism_classifier.h"
#include "eval/dataset/dataset_writer.h"
#include "eval/studies/range_eval.h"
#include "tests/test_util.h"

namespace tofir::eval {
namespace {

namespace fs = std::filesystem;

TEST(RangeTraining, TrainsOnHeldOutWorldsAndWritesLoadableModels) {
  const fs::path dir = testing::TempDir("range_training");
  DatasetOptions data;
  data.source = std::string(TOFIR_SOURCE_DIR) + "/tests/data/dataset/range_training_spec.yaml";
  data.frames = 20;
  data.out = (dir / "data").string();
  data.sensors = {"tof", "thermal"};
  data.progress = nullptr;
  WriteDataset(data);

  RangeTrainingOptions o;
  o.data_dirs = {data.out};
  o.models_dir = (dir / "models").string();
  o.progress = false;
  o.svm_subsample = 500;
  const nlohmann::json r = TrainRangeDetector(o);
  EXPECT_GT(r["frames"]["train"].get<int>(), 0);
  EXPECT_GT(r["frames"]["validation"].get<int>(), 0);
  EXPECT_GT(r["frames"]["test"].get<int>(), 0);
  for (const char* set : {"shape", "shape+ir"}) {
    const nlohmann::json& s = r["segments"][set];
    EXPECT_GT(s["train_positives"].get<int>(), 0) << set;
    // On 240 frames the shape model reaches 0.92 (docs/range_detector.md); 0.7 is far above
    // chance and leaves room for the few frames here.
    EXPECT_GT(s["test_auc"].get<double>(), 0.7) << set;
  }
  for (const char* name : {"range_shape.yml.gz", "range_shape_ir.yml.gz", "range_training.json"}) {
    EXPECT_TRUE(fs::exists(dir / "models" / name)) << name;
  }
  const detector::SegmentClassifier shape =
      detector::SegmentClassifier::Load((dir / "models" / "range_shape.yml.gz").string());
  EXPECT_EQ(shape.feature_set(), detector::RangeFeatureSet::kShape);
  EXPECT_EQ(shape.band_count(), 4);
  // The second layer is written exactly when the validation worlds' prisms hold both classes.
  const fs::path prisms = dir / "models" / "range_prisms_layered_shape.yml.gz";
  ASSERT_EQ(fs::exists(prisms),
            r["segments"]["shape"]["second_layer"].contains("layered_test_auc"));
  if (fs::exists(prisms)) {
    EXPECT_EQ(detector::PrismClassifier::Load(prisms.string()).set,
              detector::PrismFeatureSet::kLayered);
  }
  // eval-detector with these models and the shipped thermal classifier.
  fs::copy_file(core::AssetPath("models/mlp.yml.gz"), dir / "models" / "mlp.yml.gz");
  RangeEvalOptions e;
  e.data_dirs = {data.out};
  e.models_dir = (dir / "models").string();
  e.out_dir = (dir / "report").string();
  e.progress = false;
  const nlohmann::json summary = EvalDetectors(e);
  EXPECT_EQ(summary["frames"].get<int>(), r["frames"]["test"].get<int>());
  // Both first layers and the fusion, and the second layers train-range could train.
  EXPECT_EQ(summary["variants"].size(), fs::exists(prisms) ? 7u : 3u);
  for (const auto& [name, v] : summary["variants"].items()) {
    EXPECT_EQ(v["depth_sensor"], "tof") << name;
    ASSERT_EQ(v["categories"].size(), PersonCategoryNames().size()) << name;
    const nlohmann::json& all = v["categories"]["all"];
    EXPECT_GE(all["max_recall"].get<double>(), 0.0) << name;
    EXPECT_LE(all["max_recall"].get<double>(), 1.0) << name;
    EXPECT_EQ(all["error_by_range"].size(), 4u) << name;
    // A category counts a subset of the people.
    int in_categories = 0;
    for (const std::string& c : PersonCategoryNames()) {
      if (c != "all") in_categories += v["categories"][c]["people"].get<int>();
    }
    EXPECT_LE(in_categories, all["people"].get<int>()) << name;
  }
  EXPECT_FALSE(summary["claims"].empty());
  for (const nlohmann::json& c : summary["claims"]) EXPECT_TRUE(c["reproduced"].is_boolean());
  for (const char* file :
       {"summary.json", "report.html", "pr_tof_3d_layer_1.csv", "pr_tof_3d_layer_1_easy.csv"}) {
    EXPECT_TRUE(fs::exists(dir / "report" / file)) << file;
  }
}

}  // namespace
}  // namespace tofir::eval
