#include "eval/studies/range_eval.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "core/error.h"
#include "core/math.h"
#include "core/progress.h"
#include "detector/person_pipeline.h"
#include "detector/range/range_detector.h"
#include "detector/thermal/thermal_classifier.h"
#include "eval/metrics/detection_pr.h"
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

// One detector under evaluation: a name and what it detects in a frame (rig frame).
struct Variant {
  std::string name;
  std::function<std::vector<Detection>(const SplitRangeFrame&)> detect;
};

// c / (2 f) of the ToF preset the calibration names (a scenario's modulation override is not in
// the dataset's files).
double UnambiguousRange_m(const core::SensorCalibration& tof) {
  return core::kSpeedOfLight_mps /
         (2e6 * sensors::LoadSensorPreset(tof.model).Number("modulation_mhz"));
}

// The detectors to evaluate; those that read the thermal camera only when every frame has it.
std::vector<Variant> Variants(const RangeEvalOptions& o,
                              const std::vector<SplitRangeFrame>& frames) {
  bool thermal = true;
  for (const SplitRangeFrame& f : frames) thermal = thermal && f.data.thermal.has_value();
  std::vector<Variant> out;
  detector::RangeDetectorConfig config;
  config.prisms.min_score = 0;  // every prism kept by the suppression: the whole curve
  for (const detector::RangeFeatureSet set :
       {detector::RangeFeatureSet::kShape, detector::RangeFeatureSet::kShapeAndInfrared}) {
    if (set == detector::RangeFeatureSet::kShapeAndInfrared && !thermal) continue;
    for (const std::string& layer : detector::RangeSettings::SecondLayerNames()) {
      detector::RangeSettings settings;
      settings.second_layer = layer;
      // train-range writes no second layer when the validation prisms lack a class.
      if (layer != "none" && !fs::exists(settings.PrismModelPath(o.models_dir, set))) continue;
      auto models = std::make_shared<detector::RangeModels>(settings.Load(o.models_dir, set));
      const std::string name =
          std::string(set == detector::RangeFeatureSet::kShape ? "3d" : "3d+ir") +
          (layer == "none" ? " layer 1" : " layer 2 " + layer);
      out.push_back({name, [models, config](const SplitRangeFrame& f) {
                       const detector::RangeDetector d(config, *models, f.data.tof, f.data.thermal,
                                                       f.X_FR);
                       return d.Detect(f.data.points_C, f.data.time_s,
                                       f.data.thermal ? &f.data.thermal_frame : nullptr);
                     }});
    }
  }
  if (thermal) {
    // The loop's default ROI classifier. A pipeline owns its classifier and is fixed to one
    // thermal calibration and rig pose over the floor: one per distinct pair, read once.
    const double unambiguous_m = UnambiguousRange_m(frames.front().data.tof);
    auto pipelines = std::make_shared<std::map<std::vector<double>, detector::PersonPipeline>>();
    out.push_back(
        {"thermal roi + depth (fusion)", [o, unambiguous_m, pipelines](const SplitRangeFrame& f) {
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
                      ->emplace(key, detector::PersonPipeline(
                                         config, thermal, f.X_FR,
                                         detector::LoadClassifier(
                                             (fs::path(o.models_dir) / "mlp.yml.gz").string())))
                      .first;
           }
           const detector::DepthCloud cloud =
               detector::CloudFromPoints(f.data.points_C, f.data.time_s, unambiguous_m, f.data.tof);
           detector::PerceptionFrames frames;
           frames.thermal = &f.data.thermal_frame;
           frames.depth = &cloud;
           return it->second.Detect(frames);
         }});
  }
  return out;
}

FrameDetections Score(const SplitRangeFrame& f, const std::vector<Detection>& found) {
  FrameDetections out;
  for (const Detection& d : found) {
    out.detections.push_back({(f.X_FR * d.position_R).head<2>(), d.score});
  }
  for (const RangePersonTruth& p : f.data.people) {
    out.people_m.push_back((f.X_FR * p.position_R).head<2>());
    out.people_range_m.push_back(p.position_R.head<2>().norm());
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

std::string Slug(std::string name) {
  for (char& ch : name) {
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  }
  return name;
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

// The PR curves with gnuplot (pr.svg, returned; empty when gnuplot fails).
std::string PlotPr(const fs::path& out, const std::vector<std::string>& names) {
  const fs::path script = out / "pr.gp";
  std::ofstream gp(script);
  gp << "set terminal svg size 720,480 dynamic\nset output '" << (out / "pr.svg").string()
     << "'\nset datafile separator ','\nset key bottom left\nset xlabel 'recall'\n"
        "set ylabel 'precision'\nset xrange [0:1]\nset yrange [0:1.02]\nset grid\nplot ";
  for (std::size_t i = 0; i < names.size(); ++i) {
    gp << (i ? ", " : "") << "'" << (out / ("pr_" + Slug(names[i]) + ".csv")).string()
       << "' every ::1 using 1:2 with lines lw 2 title '" << names[i] << "'";
  }
  gp << "\n";
  gp.close();
  if (std::system(("gnuplot '" + script.string() + "' 2>/dev/null").c_str()) != 0) return "";
  std::ifstream in(out / "pr.svg");
  return std::string(std::istreambuf_iterator<char>(in), {});
}

std::string Fixed(const nlohmann::json& v, int digits = 3) {
  if (!v.is_number()) return "—";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v.get<double>());
  return buf;
}

void WriteReport(const fs::path& out, const nlohmann::json& summary,
                 const std::vector<std::string>& names) {
  HtmlReport report("tofir eval-detector");
  report.Paragraph("Frames: " + std::to_string(summary["frames"].get<int>()) +
                   ", people: " + std::to_string(summary["people"].get<int>()) + ", match radius " +
                   Fixed(summary["match_radius_m"], 1) + " m on the floor.");
  std::vector<std::vector<std::string>> rows;
  for (const std::string& n : names) {
    const nlohmann::json& v = summary["variants"][n];
    rows.push_back({n, Fixed(v["average_precision"]), Fixed(v["log_average_miss_rate"]),
                    Fixed(v["precision_at_85_recall"]), Fixed(v["max_recall"])});
  }
  report.Table(
      {"detector", "AP", "log-average miss rate", "precision at 85 % recall", "highest recall"},
      rows);
  const std::string svg = PlotPr(out, names);
  if (!svg.empty()) report.Svg(svg, "precision-recall (pr_<detector>.csv)");
  report.Write((out / "report.html").string());
}

}  // namespace

nlohmann::json EvalDetectors(const RangeEvalOptions& o) {
  std::vector<SplitRangeFrame> loaded =
      LoadSplitRangeFrames(o.data_dirs, o.tof_sensor, o.thermal_sensor, o.progress);
  std::vector<SplitRangeFrame> frames;
  for (SplitRangeFrame& f : loaded) {
    if (o.all_frames || f.split == Split::kTest) frames.push_back(std::move(f));
  }
  if (frames.empty()) throw core::Error(o.data_dirs.front() + ": no frames to evaluate");
  fs::create_directories(o.out_dir);
  const std::vector<Variant> variants = Variants(o, frames);
  nlohmann::json summary;
  summary["frames"] = frames.size();
  summary["match_radius_m"] = kMatchRadius_m;
  std::vector<std::string> names;
  core::Progress progress("eval-detector", static_cast<int64_t>(variants.size() * frames.size()),
                          "frames", o.progress ? stderr : nullptr);
  for (const Variant& v : variants) {
    std::vector<FrameDetections> scored;
    for (const SplitRangeFrame& f : frames) {
      scored.push_back(Score(f, v.detect(f)));
      progress.Advance();
    }
    const DetectionCurve curve = MatchDetections(scored, kMatchRadius_m);
    summary["people"] = curve.people;
    summary["variants"][v.name] = {
        {"average_precision", AveragePrecision(curve)},
        {"log_average_miss_rate", LogAverageMissRate(curve)},
        {"precision_at_85_recall", PrecisionAtRecall(curve, kRecallOfThePaper)},
        {"max_recall", curve.recall.empty() ? 0.0 : curve.recall.back()},
        {"detections", curve.matches.size()},
        {"error_by_range", ErrorByRange(curve)}};
    io::WriteFileAtomic((fs::path(o.out_dir) / ("pr_" + Slug(v.name) + ".csv")).string(),
                        PrCsv(curve));
    names.push_back(v.name);
  }
  io::WriteFileAtomic((fs::path(o.out_dir) / "summary.json").string(), summary.dump(2) + "\n");
  WriteReport(o.out_dir, summary, names);
  return summary;
}

}  // namespace tofir::eval
