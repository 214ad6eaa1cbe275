#include "eval/studies/range_eval.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <sstream>

#include "core/error.h"
#include "core/math.h"
#include "core/progress.h"
#include "detector/person_pipeline.h"
#include "detector/range/range_detector.h"
#include "detector/thermal/thermal_classifier.h"
#include "eval/dataset/calibration_file.h"
#include "eval/metrics/detection_pr.h"
#include "eval/metrics/roc.h"
#include "eval/report/curve_plot.h"
#include "eval/report/report_html.h"
#include "eval/studies/range_data.h"
#include "eval/studies/range_training.h"
#include "io/atomic_file.h"
#include "sensor_models/rig/sensor_preset.h"

namespace tofir::eval {

namespace {

namespace fs = std::filesystem;
using detector::Detection;

constexpr double kRecallOfThePaper = 0.85;  // "about 85 % precision at 85 % recall"
const std::vector<double> kRangeBins_m = {0, 5, 10, 20, 1e9};

// A depth camera under evaluation and what its type decides.
struct DepthCamera {
  std::string sensor, type;  // the rig's name; tof | structured_light
  double unambiguous_m = 0;  // a ToF camera's c / 2f; 0: no wrapping (Kinect)
  double reach_m = 0;        // how far it measures a person (PersonCategory)
  std::string models_dir;    // its range models (RangeSettings::ModelsFolder)
};

// From the calibration's preset.
DepthCamera DescribeDepthCamera(const core::SensorCalibration& c, const std::string& models_dir) {
  const sensors::SensorPreset preset = sensors::LoadSensorPreset(c.model);
  DepthCamera d;
  d.sensor = c.name;
  d.type = preset.type;
  if (preset.type == "tof") {
    d.unambiguous_m = ToFUnambiguousRange_m(c);
    d.reach_m = d.unambiguous_m;
  } else {
    d.reach_m = preset.Numbers("valid_range_m").at(1);
  }
  d.models_dir = detector::RangeSettings::ModelsFolder(models_dir, preset.type);
  return d;
}

bool IsDepthCamera(const core::SensorCalibration& c) {
  const std::string type = sensors::LoadSensorPreset(c.model).type;
  return type == "tof" || type == "structured_light";
}

// The depth cameras to evaluate with: the options' or every one the first frame has.
std::vector<std::string> DepthSensors(const RangeEvalOptions& o) {
  if (!o.depth_sensors.empty()) return o.depth_sensors;
  const fs::path first = ListFrameDirs(o.data_dirs.front()).front();
  const std::string calibration =
      o.calibration.empty() ? (first / "calibration.yaml").string() : o.calibration;
  std::vector<std::string> names;
  for (const core::SensorCalibration& c : ReadCalibrationFile(calibration, "believed").sensors) {
    if (IsDepthCamera(c) && fs::exists(first / (c.name + "_depth_mm.png"))) {
      names.push_back(c.name);
    }
  }
  if (names.empty()) throw core::Error(first.string() + ": no ToF camera or Kinect depth image");
  return names;
}

// Runs of characters other than letters and digits become one '_'.
std::string Slug(const std::string& name) {
  std::string out;
  for (const char ch : name) {
    if (std::isalnum(static_cast<unsigned char>(ch))) {
      out += ch;
    } else if (!out.empty() && out.back() != '_') {
      out += '_';
    }
  }
  while (!out.empty() && out.back() == '_') out.pop_back();
  return out;
}

// One detector under evaluation: a name and what it detects in a frame (rig frame).
struct Variant {
  std::string detector;  // e.g. "3d+ir layer 2 layered"
  std::function<std::vector<Detection>(const SplitRangeFrame&)> detect;
};

Variant RangeVariant(const DepthCamera& camera, detector::RangeFeatureSet set,
                     const std::string& layer) {
  detector::RangeSettings settings;
  settings.second_layer = layer;
  auto models = std::make_shared<detector::RangeModels>(settings.Load(camera.models_dir, set));
  detector::RangeDetectorConfig config;
  config.prisms.min_score = 0;  // every prism kept by the suppression: the whole curve
  return {std::string(set == detector::RangeFeatureSet::kShape ? "3d" : "3d+ir") +
              (layer == "none" ? " layer 1" : " layer 2 " + layer),
          [models, config](const SplitRangeFrame& f) {
            const detector::RangeDetector d(config, *models, f.data.tof, f.data.thermal, f.X_FR);
            return d.Detect(f.data.points_C, f.data.time_s,
                            f.data.thermal ? &f.data.thermal_frame : nullptr);
          }};
}

// The loop's default ROI classifier on the depth camera's cloud. A pipeline owns its classifier
// and is fixed to one thermal calibration and rig pose over the floor: one per distinct pair,
// read once.
Variant FusionVariant(const DepthCamera& camera, const std::string& classifier_path) {
  auto pipelines = std::make_shared<std::map<std::vector<double>, detector::PersonPipeline>>();
  const double unambiguous_m = camera.unambiguous_m;
  return {"thermal roi + depth (fusion)",
          [classifier_path, unambiguous_m, pipelines](const SplitRangeFrame& f) {
            const core::SensorCalibration& thermal = *f.data.thermal;
            const core::CameraIntrinsics& k = thermal.intrinsics;
            std::vector<double> key(f.X_FR.data(), f.X_FR.data() + 16);
            key.insert(key.end(), thermal.X_RS.data(), thermal.X_RS.data() + 16);
            key.insert(key.end(), {k.fx, k.fy, k.cx, k.cy, static_cast<double>(k.width),
                                   static_cast<double>(k.height)});
            key.insert(key.end(), k.distortion.begin(), k.distortion.end());
            auto it = pipelines->find(key);
            if (it == pipelines->end()) {
              detector::PipelineConfig config;
              config.kind = detector::PipelineKind::kFusion;
              it = pipelines
                       ->emplace(
                           key, detector::PersonPipeline(config, thermal, f.X_FR,
                                                         detector::LoadClassifier(classifier_path)))
                       .first;
            }
            const detector::DepthCloud cloud = detector::CloudFromPoints(
                f.data.points_C, f.data.time_s, unambiguous_m, f.data.tof);
            detector::PerceptionFrames frames;
            frames.thermal = &f.data.thermal_frame;
            frames.depth = &cloud;
            return it->second.Detect(frames);
          }};
}

// The detectors to evaluate with one depth camera; those that read the thermal camera only when
// every frame has it.
std::vector<Variant> Variants(const RangeEvalOptions& o, const DepthCamera& camera,
                              const std::vector<SplitRangeFrame>& frames) {
  const bool thermal = AllHaveThermal(frames);
  std::vector<Variant> out;
  for (const detector::RangeFeatureSet set :
       {detector::RangeFeatureSet::kShape, detector::RangeFeatureSet::kShapeAndInfrared}) {
    if (set == detector::RangeFeatureSet::kShapeAndInfrared && !thermal) continue;
    for (const std::string& layer : detector::RangeSettings::SecondLayerNames()) {
      detector::RangeSettings settings;
      settings.second_layer = layer;
      // train-range writes no second layer when the validation prisms lack a class.
      if (layer != "none" && !fs::exists(settings.PrismModelPath(camera.models_dir, set))) {
        continue;
      }
      out.push_back(RangeVariant(camera, set, layer));
    }
  }
  if (thermal)
    out.push_back(FusionVariant(camera, (fs::path(o.models_dir) / "mlp.yml.gz").string()));
  return out;
}

// The first layers' segment ROC and PR on the frames (a segment is a person's when at least half
// its pixels show one; train-range's rule), per feature set: MODELS' flying-pixel threshold, the
// detector's default cuts; REPORT/roc_segments_<camera>_<set>.csv.
nlohmann::json SegmentScores(const DepthCamera& camera, const std::vector<SplitRangeFrame>& frames,
                             const fs::path& out) {
  nlohmann::json result;
  for (const detector::RangeFeatureSet set :
       {detector::RangeFeatureSet::kShape, detector::RangeFeatureSet::kShapeAndInfrared}) {
    if (set == detector::RangeFeatureSet::kShapeAndInfrared && !AllHaveThermal(frames)) continue;
    detector::RangeSettings first_layer;
    first_layer.second_layer = "none";
    const detector::SegmentClassifier c = first_layer.Load(camera.models_dir, set).segments;
    detector::FlyingPixelConfig flying;
    flying.max_z_variance_m2 = c.flying_pixel_max_z_variance_m2();
    std::vector<double> scores;
    std::vector<int> labels;
    for (const SplitRangeFrame& f : frames) {
      for (const detector::LabelledSegment& l :
           LabelSegments(f, set, flying, detector::RangeDetectorConfig{}.segments)) {
        scores.push_back(c.Probability(l.features, l.height_m));
        labels.push_back(l.label);
      }
    }
    const int positives = static_cast<int>(std::count(labels.begin(), labels.end(), 1));
    nlohmann::json& r = result[detector::RangeFeatureSetName(set)];
    r = {{"segments", labels.size()}, {"positives", positives}};
    if (positives == 0 || positives == static_cast<int>(labels.size())) {
      r["roc_auc"] = r["average_precision"] = nullptr;
      continue;
    }
    const RocCurve roc = ComputeRoc(scores, labels);
    r["roc_auc"] = Auc(roc);
    r["average_precision"] = AveragePrecision(roc);
    io::WriteFileAtomic((out / ("roc_segments_" + camera.sensor + "_" +
                                Slug(detector::RangeFeatureSetName(set)) + ".csv"))
                            .string(),
                        RocCsv(roc));
  }
  return result;
}

// A frame's detections and people on the floor, those outside `category` ignored.
FrameDetections Score(const SplitRangeFrame& f, const std::vector<Detection>& found,
                      const std::string& category, double reach_m) {
  FrameDetections out;
  for (const Detection& d : found) {
    out.detections.push_back({(f.X_FR * d.position_R).head<2>(), d.score});
  }
  for (const RangePersonTruth& p : f.data.people) {
    const double range_m = p.position_R.head<2>().norm();
    out.people_m.push_back((f.X_FR * p.position_R).head<2>());
    out.people_range_m.push_back(range_m);
    out.people_ignored.push_back(!InPersonCategory(category, p, range_m, reach_m));
  }
  return out;
}

// Median localisation error of the true positives per range bin.
nlohmann::json ErrorByRange(const DetectionCurve& c) {
  nlohmann::json bins = nlohmann::json::array();
  for (std::size_t b = 0; b + 1 < kRangeBins_m.size(); ++b) {
    std::vector<double> errors;
    for (const DetectionMatch& m : c.matches) {
      if (m.true_positive && m.range_m >= kRangeBins_m[b] && m.range_m < kRangeBins_m[b + 1]) {
        errors.push_back(m.error_m);
      }
    }
    std::sort(errors.begin(), errors.end());
    bins.push_back(
        {{"from_m", kRangeBins_m[b]},
         {"to_m",
          kRangeBins_m[b + 1] > 1e8 ? nlohmann::json() : nlohmann::json(kRangeBins_m[b + 1])},
         {"matches", errors.size()},
         {"median_error_m",
          errors.empty() ? nlohmann::json() : nlohmann::json(errors[errors.size() / 2])}});
  }
  return bins;
}

nlohmann::json CurveSummary(const DetectionCurve& curve) {
  return {{"people", curve.people},
          {"average_precision", AveragePrecision(curve)},
          {"log_average_miss_rate", LogAverageMissRate(curve)},
          {"precision_at_85_recall", PrecisionAtRecall(curve, kRecallOfThePaper)},
          {"max_recall", curve.recall.empty() ? 0.0 : curve.recall.back()},
          {"detections", curve.matches.size()},
          {"error_by_range", ErrorByRange(curve)}};
}

std::string CsvName(const std::string& variant, const std::string& category) {
  return "pr_" + Slug(variant) + (category == "all" ? "" : "_" + category) + ".csv";
}

std::string PrCsv(const DetectionCurve& c) {
  std::ostringstream csv;
  csv << "recall,precision,threshold,fppf\n";
  for (std::size_t i = 0; i < c.recall.size(); ++i) {
    csv << c.recall[i] << "," << c.precision[i] << "," << c.threshold[i] << "," << c.fppf[i]
        << "\n";
  }
  return csv.str();
}

// The PR curves of one category with gnuplot (<stem>.svg, returned; empty when gnuplot fails).
std::string PlotPr(const fs::path& out, const std::string& stem,
                   const std::vector<std::string>& names, const std::string& category) {
  std::vector<PlotCurve> curves;
  for (const std::string& n : names) curves.push_back({(out / CsvName(n, category)).string(), n});
  CurvePlotStyle style;
  style.x_label = "recall";
  style.y_label = "precision";
  style.key = "outside right";
  style.width_px = 760;
  style.height_px = 520;
  return PlotCurves(out, stem, curves, style);
}

std::string Fixed(const nlohmann::json& v, int digits = 3) {
  if (!v.is_number()) return "—";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v.get<double>());
  return buf;
}

const nlohmann::json& Metric(const nlohmann::json& summary, const std::string& variant,
                             const std::string& category, const std::string& metric) {
  static const nlohmann::json kNone;
  if (!summary["variants"].contains(variant)) return kNone;
  return summary["variants"][variant]["categories"][category][metric];
}

double Number(const nlohmann::json& v) {
  return v.is_number() ? v.get<double>() : std::numeric_limits<double>::quiet_NaN();
}

// The paper's claims (its figures quoted) next to what these frames give, with a verdict each.
nlohmann::json Claims(const nlohmann::json& summary, const std::vector<DepthCamera>& cameras) {
  nlohmann::json claims = nlohmann::json::array();
  for (const DepthCamera& cam : cameras) {
    const std::string s = cam.sensor + " ";
    // (a) IR features improve the PR curve: AP with and without them, layer by layer.
    for (const std::string layer : {"layer 1", "layer 2 paper", "layer 2 layered"}) {
      const double shape = Number(Metric(summary, s + "3d " + layer, "all", "average_precision"));
      const double ir = Number(Metric(summary, s + "3d+ir " + layer, "all", "average_precision"));
      if (std::isnan(shape) || std::isnan(ir)) continue;
      claims.push_back({{"claim", "(a) IR features improve the PR curve"},
                        {"paper", "3D + IR PR curve above 3D alone"},
                        {"here", cam.sensor + " " + layer + ": AP " + Fixed(shape) + " 3d, " +
                                     Fixed(ir) + " 3d+ir"},
                        {"reproduced", ir > shape}});
    }
    // (b) logistic regression nearly as good as an RBF SVM (train-range's segment scores).
    std::ifstream in(fs::path(cam.models_dir) / "range_training.json");
    if (in) {
      const nlohmann::json t = nlohmann::json::parse(in, nullptr, false);
      for (const std::string set : {"shape", "shape+ir"}) {
        if (t.is_discarded() || !t.contains("segments") || !t["segments"].contains(set)) continue;
        const nlohmann::json& c = t["segments"][set]["svm_vs_logistic"];
        const double lr = Number(c["logistic_test_auc"]), svm = Number(c["svm_test_auc"]);
        claims.push_back(
            {{"claim", "(b) logistic regression nearly as good as an RBF SVM"},
             {"paper", "logistic models work nearly as well as the RBF SVM"},
             {"here", cam.sensor + " " + set + " segments (same subsample): AUC logistic " +
                          Fixed(lr) + ", SVM " + Fixed(svm)},
             {"reproduced", std::abs(svm - lr) <= 0.02}});
      }
    }
    // (c) the second layer does worse than the first; the fix keeps more of the probability map.
    for (const std::string set : {"3d", "3d+ir"}) {
      const double first =
          Number(Metric(summary, s + set + " layer 1", "all", "average_precision"));
      const double paper =
          Number(Metric(summary, s + set + " layer 2 paper", "all", "average_precision"));
      const double layered =
          Number(Metric(summary, s + set + " layer 2 layered", "all", "average_precision"));
      if (std::isnan(first) || std::isnan(paper)) continue;
      claims.push_back(
          {{"claim", "(c) the second layer does worse than the first"},
           {"paper", "second layer worse: its prism features discard too much"},
           {"here", cam.sensor + " " + set + ": AP layer 1 " + Fixed(first) + ", layer 2 paper " +
                        Fixed(paper) + ", layered (the fix) " + Fixed(layered)},
           {"reproduced", paper < first}});
    }
    // (d) about 85 % precision at 85 % recall from range data alone on an easy set, less with
    // tripods, sitting and occluded people. The paper's detector has both layers; the first
    // layer and the layered fix are shown too.
    for (const std::string layer : {"layer 2 paper", "layer 1", "layer 2 layered"}) {
      const std::string v = s + "3d " + layer;
      if (!summary["variants"].contains(v)) continue;
      const auto people = [&](const std::string& cat) {
        const nlohmann::json& n = Metric(summary, v, cat, "people");
        return n.is_number() ? n.get<int>() : 0;
      };
      const double easy = Number(Metric(summary, v, "easy", "precision_at_85_recall"));
      std::string text = cam.sensor + " 3d " + layer + ": easy " + Fixed(easy, 2) + " (" +
                         std::to_string(people("easy")) + " people)";
      bool falls = true;
      for (const std::string cat : {"tripod", "sitting", "occluded"}) {
        const double p = Number(Metric(summary, v, cat, "precision_at_85_recall"));
        text += ", " + cat + " " + Fixed(p, 2) + " (" + std::to_string(people(cat)) + ")";
        if (people(cat) > 0) falls = falls && p < easy;
      }
      claims.push_back({{"claim", "(d) precision at 85 % recall, range data alone"},
                        {"paper",
                         "about 0.85 on an easy set; worse with tripods, sitting, "
                         "occluded"},
                        {"here", text},
                        {"reproduced", people("easy") > 0 && easy >= 0.8 && falls}});
    }
  }
  return claims;
}

void WriteReport(const fs::path& out, const nlohmann::json& summary,
                 const std::vector<std::string>& names) {
  HtmlReport report("tofir eval-detector");
  report.Paragraph("Frames: " + std::to_string(summary["frames"].get<int>()) + ", match radius " +
                   Fixed(summary["match_radius_m"], 1) +
                   " m on the floor. Categories (docs/range_detector.md): all = every person; "
                   "the others only people the depth image shows whole, within the camera's "
                   "reach (easy: standing or walking, carrying nothing, visible fraction >= 0.8; "
                   "tripod; sitting; occluded: 0.2-0.7 visible); everyone else is ignored.");
  report.Heading("The paper's claims");
  std::vector<std::vector<std::string>> claim_rows;
  for (const nlohmann::json& c : summary["claims"]) {
    claim_rows.push_back({c["claim"].get<std::string>(), c["paper"].get<std::string>(),
                          c["here"].get<std::string>(),
                          c["reproduced"].get<bool>() ? "yes" : "no"});
  }
  report.Table({"claim", "the paper", "here", "reproduced"}, claim_rows);
  report.Heading("Segments (first layer)");
  std::vector<std::vector<std::string>> segment_rows;
  for (const auto& [camera, d] : summary["depth_sensors"].items()) {
    for (const auto& [set, r] : d["segments"].items()) {
      segment_rows.push_back({camera, set, std::to_string(r["segments"].get<int>()),
                              std::to_string(r["positives"].get<int>()), Fixed(r["roc_auc"]),
                              Fixed(r["average_precision"])});
    }
  }
  report.Table({"depth camera", "features", "segments", "a person's", "ROC AUC", "AP"},
               segment_rows);
  report.Heading("Detectors");
  std::vector<std::vector<std::string>> rows;
  for (const std::string& n : names) {
    std::vector<std::string> row = {n};
    for (const char* metric : {"average_precision", "log_average_miss_rate"}) {
      row.push_back(Fixed(Metric(summary, n, "all", metric)));
    }
    for (const std::string& cat : PersonCategoryNames()) {
      row.push_back(Fixed(Metric(summary, n, cat, "precision_at_85_recall"), 2) + " (" +
                    std::to_string(Metric(summary, n, cat, "people").get<int>()) + ")");
    }
    rows.push_back(row);
  }
  std::vector<std::string> header = {"detector", "AP (all)", "log-average miss rate (all)"};
  for (const std::string& cat : PersonCategoryNames()) {
    header.push_back("precision at 85 % recall, " + cat + " (people)");
  }
  report.Table(header, rows);
  for (const std::string cat : {"all", "easy"}) {
    const std::string svg =
        PlotPr(out, cat == std::string("all") ? "pr" : "pr_" + std::string(cat), names, cat);
    if (!svg.empty()) report.Svg(svg, std::string("precision-recall, ") + cat + " people");
  }
  report.Write((out / "report.html").string());
}

// The frames of one depth camera that the evaluation uses.
std::vector<SplitRangeFrame> LoadFrames(const RangeEvalOptions& o, const std::string& sensor) {
  std::vector<SplitRangeFrame> loaded =
      LoadSplitRangeFrames(o.data_dirs, sensor, o.thermal_sensor, o.progress, o.calibration);
  std::vector<SplitRangeFrame> frames;
  for (SplitRangeFrame& f : loaded) {
    if (o.all_frames || f.split == Split::kTest) frames.push_back(std::move(f));
  }
  if (frames.empty()) throw core::Error(o.data_dirs.front() + ": no frames to evaluate");
  return frames;
}

}  // namespace

const std::vector<std::string>& PersonCategoryNames() {
  static const std::vector<std::string> names = {"all", "easy", "tripod", "sitting", "occluded"};
  return names;
}

bool InPersonCategory(const std::string& category, const RangePersonTruth& p, double range_m,
                      double reach_m) {
  if (category == "all") return true;
  if (p.truncated || range_m > reach_m) return false;
  const bool upright = p.pose == "standing" || p.pose == "walking";
  const bool whole = p.visible_fraction >= 0.8;
  if (category == "easy") return upright && p.carrying == "none" && whole;
  if (category == "tripod") return upright && p.carrying == "tripod" && whole;
  if (category == "sitting") return p.pose == "sitting" && whole;
  if (category == "occluded") {
    return upright && p.carrying == "none" && p.visible_fraction >= 0.2 && p.visible_fraction < 0.7;
  }
  throw core::Error("unknown person category " + category);
}

nlohmann::json EvalDetectors(const RangeEvalOptions& o) {
  fs::create_directories(o.out_dir);
  nlohmann::json summary;
  summary["match_radius_m"] = kMatchRadius_m;
  std::vector<std::string> names;
  std::vector<DepthCamera> cameras;
  for (const std::string& sensor : DepthSensors(o)) {
    const std::vector<SplitRangeFrame> frames = LoadFrames(o, sensor);
    const DepthCamera camera = DescribeDepthCamera(frames.front().data.tof, o.models_dir);
    cameras.push_back(camera);
    summary["frames"] = frames.size();
    summary["depth_sensors"][sensor] = {{"type", camera.type},
                                        {"frames", frames.size()},
                                        {"reach_m", camera.reach_m},
                                        {"models", camera.models_dir},
                                        {"segments", SegmentScores(camera, frames, o.out_dir)}};
    const std::vector<Variant> variants = Variants(o, camera, frames);
    core::Progress progress("eval-detector " + sensor,
                            static_cast<int64_t>(variants.size() * frames.size()), "frames",
                            o.progress ? stderr : nullptr);
    for (const Variant& v : variants) {
      std::vector<std::vector<Detection>> found;
      for (const SplitRangeFrame& f : frames) {
        found.push_back(v.detect(f));
        progress.Advance();
      }
      const std::string name = sensor + " " + v.detector;
      nlohmann::json& entry = summary["variants"][name];
      entry["depth_sensor"] = sensor;
      entry["detector"] = v.detector;
      for (const std::string& category : PersonCategoryNames()) {
        std::vector<FrameDetections> scored;
        for (std::size_t i = 0; i < frames.size(); ++i) {
          scored.push_back(Score(frames[i], found[i], category, camera.reach_m));
        }
        const DetectionCurve curve = MatchDetections(scored, kMatchRadius_m);
        entry["categories"][category] = CurveSummary(curve);
        io::WriteFileAtomic((fs::path(o.out_dir) / CsvName(name, category)).string(), PrCsv(curve));
      }
      names.push_back(name);
    }
  }
  summary["claims"] = Claims(summary, cameras);
  io::WriteFileAtomic((fs::path(o.out_dir) / "summary.json").string(), summary.dump(2) + "\n");
  WriteReport(o.out_dir, summary, names);
  return summary;
}

}  // namespace tofir::eval
