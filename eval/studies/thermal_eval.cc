#include "eval/studies/thermal_eval.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "detector/thermal/thermal_roi.h"
#include "eval/metrics/roc.h"
#include "eval/report/curve_plot.h"
#include "eval/report/report_html.h"
#include "eval/run/scenario_session.h"
#include "eval/studies/thermal_scenes.h"
#include "eval/studies/thermal_training.h"
#include "io/atomic_file.h"

namespace tofir::eval {
namespace fs = std::filesystem;
namespace {

// CPU seconds of the calling thread: speeds per core that hold on a loaded, shared machine
// (wall-clock rates there fall with every other process).
double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// Dickens et al. Table I (MATLAB R2010b, 2.8 GHz Pentium 4); SVM from the longer version.
const std::map<std::string, double> kPaperSpeed = {
    {"template", 4830}, {"parzen", 552}, {"mlp", 1227}, {"svm", 1677}};

std::string Fmt(const char* format, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), format, v);
  return buf;
}

// ROC plot of all classifiers with gnuplot: roc.svg (returned, for the page; empty string when
// gnuplot fails) and the same plot as roc.png.
std::string PlotRoc(const fs::path& out, const std::vector<std::string>& names) {
  std::vector<PlotCurve> curves;
  for (const std::string& n : names) curves.push_back({(out / ("roc_" + n + ".csv")).string(), n});
  CurvePlotStyle style;
  style.x_label = "false positive rate";
  style.y_label = "true positive rate";
  style.steps = true;
  style.png = true;
  return PlotCurves(out, "roc", curves, style);
}

// Classifications per CPU second of one classifier on the ROIs (one thread, >= 0.2 s of work).
double MeasureSpeed(const detector::ThermalClassifier& c, const detector::LabelledRois& rois) {
  double sink = 0;
  long count = 0;
  const double start = ThreadCpuSeconds();
  double elapsed = 0;
  do {
    for (const detector::RoiSample& roi : rois.rois) sink += c.Score(roi);
    count += static_cast<long>(rois.rois.size());
    elapsed = ThreadCpuSeconds() - start;
  } while (elapsed < 0.2);
  if (sink == 12345.678) std::printf(" ");  // keeps the scores alive
  return count / elapsed;
}

// An 8-bit colour view of a frame with each ROI drawn: green person, red not.
std::string FramePng(const ThermalFrameData& frame, const detector::ThermalIntensity& intensity,
                     const std::vector<detector::Roi>& rois, const std::vector<bool>& person) {
  cv::Mat gray(frame.image.size(), CV_8U);
  for (int y = 0; y < gray.rows; ++y) {
    for (int x = 0; x < gray.cols; ++x) {
      const float v = frame.image.at<float>(y, x);
      const double t =
          std::isfinite(v) ? (v - (intensity.lo - 8)) / (intensity.hi - intensity.lo + 8) : 0;
      gray.at<uint8_t>(y, x) = cv::saturate_cast<uint8_t>(255 * t);
    }
  }
  cv::Mat colour;
  cv::applyColorMap(gray, colour, cv::COLORMAP_INFERNO);
  cv::resize(colour, colour, colour.size() * 2, 0, 0, cv::INTER_NEAREST);
  for (std::size_t i = 0; i < rois.size(); ++i) {
    const cv::Rect r(rois[i].box.x * 2, rois[i].box.y * 2, rois[i].box.width * 2,
                     rois[i].box.height * 2);
    cv::rectangle(colour, r, person[i] ? cv::Scalar(0, 255, 0) : cv::Scalar(0, 0, 255), 2);
  }
  std::vector<uint8_t> bytes;
  cv::imencode(".png", colour, bytes);
  return std::string(bytes.begin(), bytes.end());
}

// The paper's classifier findings next to this run's (`classifiers`: summary.json's entries).
std::string PaperComparison(const nlohmann::json& classifiers) {
  std::vector<std::pair<double, std::string>> by_auc;
  for (const auto& [name, c] : classifiers.items()) {
    by_auc.emplace_back(c["auc"].get<double>(), name);
  }
  std::sort(by_auc.rbegin(), by_auc.rend());
  std::string ranking;
  for (const auto& [auc, name] : by_auc) {
    ranking += (ranking.empty() ? "" : ", ") + name + " " + Fmt("%.2f", auc);
  }
  auto max_tpr = [&](const char* name) {
    return Fmt("%.0f %%", 100 * classifiers[name]["max_tpr"].get<double>());
  };
  return "Paper: the template is significantly poorer than the Parzen classifier and the MLP, "
         "which perform alike; the Parzen classifier stops at 98 % TPR (finite window), the MLP "
         "reaches 100 % and is chosen; the longer version adds the SVM. Here, by held-out AUC: " +
         ranking + "; the template is " +
         (by_auc.back().second == "template" ? "the weakest" : "not the weakest") +
         ", the MLP is " + (by_auc.front().second == "mlp" ? "the best" : "not the best") +
         "; maximum TPR: Parzen " + max_tpr("parzen") + ", MLP " + max_tpr("mlp") + ".";
}

struct SegmentationRow {
  int frames = 0, people = 0, rois = 0, person_rois = 0, spurious = 0, found = 0;
  double seconds = 0;
};

// People a detector should find: at least 70 % visible and 30 px in the thermal image.
bool Findable(const ThermalPersonLabel& p) {
  return p.visible_fraction >= 0.7 && p.visible_pixels >= 30;
}

struct StressResult {
  int people = 0, segmented = 0, frames = 0;
  std::vector<int> detected, false_alarms;  // per classifier
};

// Renders `frames` scenes (tunnel or office) with the options and runs window segmentation +
// every classifier. A person counts as detected when an ROI holding them is accepted.
StressResult RunStress(const ThermalSceneOptions& base, int frames, int threads,
                       const std::vector<std::unique_ptr<detector::ThermalClassifier>>& models,
                       const fs::path& tmp) {
  StressResult result;
  result.detected.assign(models.size(), 0);
  result.false_alarms.assign(models.size(), 0);
  const detector::SegmentationConfig config;
  for (int k = 0; k < frames; ++k) {
    ThermalSceneOptions o = base;
    o.world_seed = 5000 + k;  // worlds never used for training
    ScenarioSession session(MakeThermalScene(o));
    const fs::path dir = tmp / ("frame" + std::to_string(k));
    fs::remove_all(dir);
    session.WriteFrame(0.0, k, dir.string(), threads);
    const ThermalFrameData frame = LoadThermalFrame(dir.string());
    const detector::ThermalIntensity intensity =
        detector::MakeIntensity(frame.image, frame.relative, config);
    std::vector<std::vector<bool>> found(models.size() + 1,
                                         std::vector<bool>(frame.people.size(), false));
    for (const detector::Roi& roi : detector::Segment(intensity, config)) {
      const detector::RoiSample sample = detector::MakeRoiSample(intensity, roi);
      const RoiTruth truth = LabelRoi(frame, roi);
      if (truth.person >= 0) found[models.size()][truth.person] = true;
      for (std::size_t m = 0; m < models.size(); ++m) {
        const bool person = models[m]->IsPerson(sample);
        if (person && truth.person >= 0) found[m][truth.person] = true;
        if (person && truth.category == RoiCategory::kNotPerson) ++result.false_alarms[m];
      }
    }
    for (std::size_t p = 0; p < frame.people.size(); ++p) {
      if (!Findable(frame.people[p])) continue;
      ++result.people;
      result.segmented += found[models.size()][p];
      for (std::size_t m = 0; m < models.size(); ++m) result.detected[m] += found[m][p];
    }
    ++result.frames;
    fs::remove_all(dir);
  }
  return result;
}

using Models = std::vector<std::unique_ptr<detector::ThermalClassifier>>;

// One paragraph on the data: frames, held-out frames and test ROIs by category.
std::string DataParagraph(const std::string& data_dir, const std::vector<std::string>& dirs,
                          const std::vector<Split>& split, bool all_frames, const RoiSet& test) {
  int test_frames = 0;
  for (Split s : split) test_frames += s == Split::kTest;
  const std::string held_out =
      all_frames ? " evaluated (--all-frames: every frame, for a dataset never trained on); "
                 : " held out (worlds never seen in training); ";
  return data_dir + ": " + std::to_string(dirs.size()) + " thermal frames, " +
         std::to_string(test_frames) + held_out + std::to_string(test.rois.rois.size()) +
         " test ROIs: " + std::to_string(test.Count(RoiCategory::kSinglePerson)) +
         " single people, " + std::to_string(test.Count(RoiCategory::kGroup)) + " groups, " +
         std::to_string(test.Count(RoiCategory::kPartialPerson)) + " partial people, " +
         std::to_string(test.Count(RoiCategory::kNotPerson)) + " not people.";
}

// ROC and speed per classifier on the held-out test ROIs: roc_<name>.csv, scores_<name>.csv,
// the two tables and the ROC plot. Returns the console lines.
std::string EvaluateClassifiers(const Models& models, const RoiSet& test, const fs::path& out,
                                HtmlReport* report, nlohmann::json* summary) {
  std::vector<std::vector<std::string>> roc_rows, speed_rows;
  std::vector<std::string> names;
  std::string console;
  for (const auto& model : models) {
    const std::string name = model->Name();
    names.push_back(name);
    std::vector<double> scores;
    for (const detector::RoiSample& roi : test.rois.rois) scores.push_back(model->Score(roi));
    const RocCurve curve = ComputeRoc(scores, test.rois.labels);
    io::WriteFileAtomic((out / ("roc_" + name + ".csv")).string(), RocCsv(curve));
    std::string csv = "score,label\n";
    for (std::size_t i = 0; i < scores.size(); ++i) {
      csv += Fmt("%.17g", scores[i]) + "," + std::to_string(test.rois.labels[i]) + "\n";
    }
    io::WriteFileAtomic((out / ("scores_" + name + ".csv")).string(), csv);
    const double auc = Auc(curve);
    const double tpr1 = TprAtFpr(curve, 0.01), tpr5 = TprAtFpr(curve, 0.05);
    const double max_tpr = MaxTpr(scores, test.rois.labels, model->ScoreFloor());
    const double speed = MeasureSpeed(*model, test.rois);
    (*summary)["classifiers"][name] = {{"auc", auc},
                                       {"tpr_at_fpr_1pct", tpr1},
                                       {"tpr_at_fpr_5pct", tpr5},
                                       {"max_tpr", max_tpr},
                                       {"classifications_per_s", speed},
                                       {"paper_matlab_per_s", kPaperSpeed.at(name)}};
    roc_rows.push_back(
        {name, Fmt("%.4f", auc), Fmt("%.3f", tpr1), Fmt("%.3f", tpr5), Fmt("%.3f", max_tpr)});
    speed_rows.push_back({name, Fmt("%.0f", speed), Fmt("%.0f", kPaperSpeed.at(name)),
                          Fmt("%.0fx", speed / kPaperSpeed.at(name))});
    console += "  " + name + ": AUC " + Fmt("%.4f", auc) + ", " + Fmt("%.0f", speed) +
               " classifications/s\n";
  }
  report->Heading("ROC of the four classifiers (held-out test ROIs)");
  report->Table({"classifier", "AUC", "TPR at FPR 1 %", "TPR at FPR 5 %", "max TPR"}, roc_rows);
  const std::string svg = PlotRoc(out, names);
  if (!svg.empty()) report->Svg(svg, "ROC curves (roc_<classifier>.csv)");
  report->Heading(
      "Classifier speed (per CPU second of one thread, patch resampling and features included)");
  report->Table({"classifier", "classifications/s (tofir)", "paper (MATLAB, P4 2.8 GHz)", "ratio"},
                speed_rows);
  return console;
}

// Adds one frame's segmentation to its row: ROIs, spurious ROIs, and the findable people that
// some ROI holds.
void ScoreSegmentation(const ThermalFrameData& frame, const std::vector<detector::Roi>& rois,
                       SegmentationRow* row) {
  std::vector<int> per_person(frame.people.size(), 0);
  for (const detector::Roi& roi : rois) {
    const RoiTruth truth = LabelRoi(frame, roi);
    ++row->rois;
    if (truth.category == RoiCategory::kNotPerson) {
      ++row->spurious;
    } else if (truth.person >= 0) {
      ++per_person[truth.person];
    }
  }
  for (std::size_t p = 0; p < frame.people.size(); ++p) {
    if (!Findable(frame.people[p])) continue;
    ++row->people;
    row->person_rois += per_person[p];
    row->found += per_person[p] > 0;
  }
}

// The segmentation table (one row per method/environment), also into the summary.
void ReportSegmentation(const std::map<std::string, SegmentationRow>& seg, HtmlReport* report,
                        nlohmann::json* summary) {
  std::vector<std::vector<std::string>> seg_rows;
  for (const auto& [key, row] : seg) {
    seg_rows.push_back(
        {key, std::to_string(row.frames), std::to_string(row.people),
         Fmt("%.2f", row.people ? static_cast<double>(row.person_rois) / row.people : 0),
         Fmt("%.2f", row.people ? static_cast<double>(row.found) / row.people : 0),
         Fmt("%.2f", static_cast<double>(row.spurious) / std::max(1, row.frames)),
         Fmt("%.0f", row.frames / std::max(1e-9, row.seconds))});
    (*summary)["segmentation"][key] = {
        {"frames", row.frames},
        {"people", row.people},
        {"rois_per_person", row.people ? static_cast<double>(row.person_rois) / row.people : 0},
        {"people_found", row.found},
        {"spurious_rois", row.spurious}};
  }
  report->Heading("Segmentation: window vs Otsu vs edge + intensity (all frames)");
  report->Table({"method/environment", "frames", "people (>=70 % visible)", "ROIs per person",
                 "people with an ROI", "spurious ROIs per frame", "frames per CPU s"},
                seg_rows);
}

// Segmentation comparison over all frames (segmentation is not trained), with example frames:
// the first test frame of each held-out world (at most 4), window segmentation + MLP decisions.
void CompareSegmentation(const std::vector<std::string>& dirs, const std::vector<Split>& split,
                         const std::vector<std::string>& worlds, const Models& models,
                         HtmlReport* report, nlohmann::json* summary) {
  std::map<std::string, SegmentationRow> seg;  // key: method/environment
  std::vector<std::string> examples;
  std::set<std::string> example_worlds;  // one example per held-out world
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    const ThermalFrameData frame = LoadThermalFrame(dirs[i]);
    for (const char* m : {"window", "otsu", "edge"}) {
      detector::SegmentationConfig c;
      c.method = detector::ParseSegmentationMethod(m);
      const double t0 = ThreadCpuSeconds();
      const detector::ThermalIntensity intensity =
          detector::MakeIntensity(frame.image, frame.relative, c);
      const std::vector<detector::Roi> rois = detector::Segment(intensity, c);
      SegmentationRow& row = seg[std::string(m) + "/" + frame.Environment()];
      row.seconds += ThreadCpuSeconds() - t0;
      ++row.frames;
      ScoreSegmentation(frame, rois, &row);
      if (std::string(m) == "window" && split[i] == Split::kTest && examples.size() < 4 &&
          example_worlds.insert(worlds[i]).second) {
        std::vector<bool> person;
        for (const detector::Roi& roi : rois) {
          person.push_back(models[2]->IsPerson(detector::MakeRoiSample(intensity, roi)));
        }
        examples.push_back(FramePng(frame, intensity, rois, person));
      }
    }
  }
  ReportSegmentation(seg, report, summary);
  report->Heading("Example test frames (window segmentation, MLP: green person, red not)");
  for (const std::string& png : examples) report->Png(png, "");
}

// One level of one stress sweep: the scenes' options.
struct StressCase {
  std::string sweep, level;
  ThermalSceneOptions scene;
};

// The stress sweeps, in report order.
std::vector<StressCase> StressCases() {
  std::vector<StressCase> cases;
  // Rock towards the window at deep-mine air (29 C dry bulb).
  for (double rock : {24.0, 26.0, 27.5, 29.0}) {
    ThermalSceneOptions o;
    o.rock_temperature_c = rock;
    o.air_temperature_c = 29.0;
    cases.push_back({"rock temperature", Fmt("%.1f C", rock), o});
  }
  // Falling air temperature: clothing cools towards the air and leaves the window.
  for (double air : {29.0, 25.0, 20.0, 15.0, 5.0}) {
    ThermalSceneOptions o;
    o.rock_temperature_c = std::min(air, 24.0);
    o.air_temperature_c = air;
    cases.push_back({"air temperature", Fmt("%.0f C", air), o});
  }
  for (double vis : {0.0, 50.0, 20.0, 8.0, 3.0}) {
    ThermalSceneOptions o;
    o.rock_temperature_c = 24.0;
    o.air_temperature_c = 29.0;
    if (vis > 0) o.mist_visibility_m = vis;
    cases.push_back({"mist visibility", vis > 0 ? Fmt("%.0f m", vis) : std::string("clear"), o});
  }
  // Relative (AGC) mode: counts without absolute scale, the window adapted to each image.
  for (bool office : {false, true}) {
    for (bool relative : {false, true}) {
      ThermalSceneOptions o;
      o.office = office;
      o.relative = relative;
      if (!office) {
        o.rock_temperature_c = 24.0;
        o.air_temperature_c = 29.0;
      }
      cases.push_back({office ? "camera mode (office)" : "camera mode (tunnel, air 29 C)",
                       relative ? "relative, adapted window" : "radiometric", o});
    }
  }
  return cases;
}

// The table row and summary entry of one stress case.
std::vector<std::string> StressRow(const StressCase& c, const StressResult& r, const Models& models,
                                   nlohmann::json* summary) {
  auto rate = [&](int n) { return r.people ? static_cast<double>(n) / r.people : 0.0; };
  std::vector<std::string> row = {c.sweep, c.level, std::to_string(r.frames),
                                  std::to_string(r.people), Fmt("%.2f", rate(r.segmented))};
  nlohmann::json j = {{"frames", r.frames}, {"people", r.people}, {"segmented", rate(r.segmented)}};
  for (std::size_t m = 0; m < models.size(); ++m) {
    row.push_back(Fmt("%.2f", rate(r.detected[m])) + " / " +
                  Fmt("%.2f", static_cast<double>(r.false_alarms[m]) / std::max(1, r.frames)));
    j[models[m]->Name()] = {{"recall", rate(r.detected[m])}, {"false_alarms", r.false_alarms[m]}};
  }
  (*summary)["stress"][c.sweep][c.level] = j;
  return row;
}

// Stress: recall of window + each classifier on freshly rendered tunnel scenes.
void RunStressSweeps(const ThermalEvalOptions& options, const Models& models, const fs::path& out,
                     HtmlReport* report, nlohmann::json* summary) {
  const fs::path tmp = out / "stress_tmp";
  std::vector<std::vector<std::string>> stress_rows;
  for (const StressCase& c : StressCases()) {
    const StressResult r = RunStress(c.scene, options.stress_frames, options.threads, models, tmp);
    stress_rows.push_back(StressRow(c, r, models, summary));
  }
  fs::remove_all(tmp);
  report->Heading("Stress: recall of the full pipeline (scenes rendered for this report)");
  report->Paragraph(
      "Tunnel scenes unless marked office. People at least 70 % visible; 'segmented': some "
      "window ROI holds them; per classifier recall / false alarms per frame at the trained "
      "threshold. Relative mode: the camera's AGC counts, segmented with the window adapted to "
      "the image (docs/detector.md) and scored by the same models, which were trained on "
      "radiometric frames.");
  std::vector<std::string> header = {"sweep", "level", "frames", "people", "segmented"};
  for (const auto& m : models) header.push_back(m->Name());
  report->Table(header, stress_rows);
}

void ReportDifferencesFromPaper(const nlohmann::json& classifiers, HtmlReport* report) {
  report->Heading("Differences from the paper, and why");
  report->Paragraph(PaperComparison(classifiers));
  report->Paragraph(
      "Data: synthetic frames from tofir's thermal renderer with exact ground-truth labels; the "
      "paper used 1800 hand-labelled ROIs from one indoor corridor, split at random. Here test "
      "(and validation) frames come from worlds never seen in training, which is much harder: "
      "frames of one world are near copies of each other, so a random frame split would reward "
      "memorising worlds (the MLP, with 80 x 12 weights, suffers most from the honest split).");
  report->Paragraph(
      "Template: the paper does not say how the regions' intensities are scaled. Compared as "
      "window-scaled temperatures, the averaged person is a dim blur and dim uniform regions at "
      "air temperature match it better than real people (AUC below 0.5); tofir divides each "
      "30 x 12 patch by its peak, so the template compares thermal patterns, not temperatures.");
  report->Paragraph(
      "Segmentation: the 26.8-37 C window keeps whole people only when their clothing is warm, "
      "i.e. the air is near skin temperature; in cooler air only skin survives and people "
      "fall apart into heads and hands (partial ROIs). Warm deep-mine air (27-31 C) puts every "
      "surface at air temperature (supports, ducts, machines) into the window too, so spurious "
      "ROIs are far more common than in the paper's corridor, and rock or mist at or above "
      "26.8 C turns the whole frame into one region (the stress table).");
  report->Paragraph(
      "Classifiers: OpenCV's ANN_MLP with its symmetric sigmoid (tanh-like) units and "
      "back-propagation; RBF SVM by OpenCV (libsvm SMO). Thresholds are chosen on validation "
      "(largest TPR - FPR). Speeds are C++ on one core of a current CPU, not MATLAB on a 2.8 GHz "
      "Pentium 4; the MLP path folds PCA and the first layer into one 12 x 960 matrix.");
}

}  // namespace

std::string EvalThermal(const ThermalEvalOptions& options) {
  // The frames with their split, the trained models and the held-out test ROIs.
  std::vector<std::string> dirs;
  std::vector<Split> split;
  std::vector<std::string> worlds;
  ReadSplit(options.data_dirs, &dirs, &split, &worlds);
  if (options.all_frames) split.assign(split.size(), Split::kTest);
  const std::string data_dir = JoinDataDirs(options.data_dirs);
  const auto models = LoadThermalModels(options.models_dir);
  const fs::path out(options.out_dir);
  fs::create_directories(out);
  const detector::SegmentationConfig config;
  const RoiSet test = CollectRois(dirs, split, Split::kTest, config);
  const int positives = test.rois.positives();
  if (positives == 0 || positives == static_cast<int>(test.rois.rois.size())) {
    throw core::Error(data_dir + ": the held-out test frames give " + std::to_string(positives) +
                      " single-person ROIs of " + std::to_string(test.rois.rois.size()) +
                      "; ROC needs both classes");
  }
  const int threads = cv::getNumThreads();
  cv::setNumThreads(1);  // speeds are per core

  // The report: data, classifiers, segmentation, stress, differences from the paper.
  HtmlReport report("tofir: thermal ROI detector (Dickens et al.) on synthetic frames");
  nlohmann::json summary;
  report.Paragraph(DataParagraph(data_dir, dirs, split, options.all_frames, test));
  const std::string console = EvaluateClassifiers(models, test, out, &report, &summary);
  CompareSegmentation(dirs, split, worlds, models, &report, &summary);
  if (options.stress_frames > 0) RunStressSweeps(options, models, out, &report, &summary);
  cv::setNumThreads(threads);
  ReportDifferencesFromPaper(summary["classifiers"], &report);

  report.Write((out / "report.html").string());
  io::WriteFileAtomic((out / "summary.json").string(), summary.dump(2) + "\n");
  return "evaluated " + std::to_string(test.rois.rois.size()) + " held-out ROIs:\n" + console +
         "wrote " + (out / "report.html").string();
}

std::string WriteThermalDemoReport(const std::string& out_dir, const std::string& models_dir) {
  std::vector<std::string> dirs;
  try {
    dirs = ListThermalFrames(out_dir);
  } catch (const core::Error&) {
    return "";  // a rig without a thermal camera: no detector page
  }
  const auto models = LoadThermalModels(models_dir);
  const detector::SegmentationConfig config;
  HtmlReport report("tofir demo: thermal ROI detector on the default scenario");
  report.Paragraph(
      "Window segmentation (26.8-37 C, 3x3 opening, connected components) of each thermal "
      "frame; every ROI scored by the four classifiers of " +
      models_dir +
      " (decision drawn: the MLP's, green person, red not). Truth: the ROI's label from the "
      "ground-truth instance image.");
  std::vector<std::string> header = {"frame", "ROI box (x y w h)", "area px", "truth"};
  for (const auto& m : models) header.push_back(m->Name() + " score");
  header.push_back("MLP decision");
  int frames = 0, rois_total = 0, people_found = 0, people_findable = 0;
  for (const std::string& dir : dirs) {
    const ThermalFrameData frame = LoadThermalFrame(dir);
    const detector::ThermalIntensity intensity =
        detector::MakeIntensity(frame.image, frame.relative, config);
    const std::vector<detector::Roi> rois = detector::Segment(intensity, config);
    std::vector<bool> person;
    std::vector<std::vector<std::string>> rows;
    std::vector<bool> found(frame.people.size(), false);
    for (const detector::Roi& roi : rois) {
      const detector::RoiSample sample = detector::MakeRoiSample(intensity, roi);
      const RoiTruth truth = LabelRoi(frame, roi);
      std::vector<std::string> row = {std::to_string(frame.frame_index),
                                      std::to_string(roi.box.x) + " " + std::to_string(roi.box.y) +
                                          " " + std::to_string(roi.box.width) + " " +
                                          std::to_string(roi.box.height),
                                      std::to_string(roi.area_px), RoiCategoryName(truth.category)};
      for (const auto& m : models) row.push_back(Fmt("%.3f", m->Score(sample)));
      person.push_back(models[2]->IsPerson(sample));
      if (person.back() && truth.person >= 0) found[truth.person] = true;
      row.push_back(person.back() ? "person" : "-");
      rows.push_back(row);
    }
    for (std::size_t p = 0; p < frame.people.size(); ++p) {
      if (!Findable(frame.people[p])) continue;
      ++people_findable;
      people_found += found[p];
    }
    report.Heading("frame " + std::to_string(frame.frame_index) + " (" + dir + ")", 3);
    report.Png(FramePng(frame, intensity, rois, person), std::to_string(rois.size()) + " ROIs");
    if (!rows.empty()) report.Table(header, rows);
    ++frames;
    rois_total += static_cast<int>(rois.size());
  }
  report.Heading("Summary");
  report.Table({"frames", "ROIs", "people >= 70 % visible", "of them detected (MLP)"},
               {{std::to_string(frames), std::to_string(rois_total),
                 std::to_string(people_findable), std::to_string(people_found)}});
  const std::string path = (fs::path(out_dir) / "report.html").string();
  report.Write(path);
  return path;
}

}  // namespace tofir::eval
