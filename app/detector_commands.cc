#include "app/detector_commands.h"

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "eval/studies/range_eval.h"
#include "eval/studies/range_training.h"
#include "eval/studies/thermal_eval.h"
#include "eval/studies/thermal_roi_export.h"
#include "eval/studies/thermal_scenes.h"
#include "eval/studies/thermal_training.h"

namespace tofir::app {
namespace {

struct DetectorOptions {
  std::vector<std::string> data;
  std::string out, models, calibration;
  std::vector<std::string> depth_sensors;
  uint64_t seed = 1;
  int worlds = 16, frames_per_world = 8, stress_frames = 3, threads = 0;
  bool all_frames = false;
};

// --data DIR, repeatable and required; `repeat` says what several folders mean.
void AddDataOption(CLI::App* command, std::vector<std::string>* data, const std::string& repeat) {
  command->add_option("--data", *data, "dataset folder (frames/NNNNNN); " + repeat)
      ->required()
      ->check(kNonEmptyPath);
}

// The evaluations' --all-frames: every frame, not only the test worlds of the split.
void AddAllFramesFlag(CLI::App* command, bool* all_frames) {
  command->add_flag("--all-frames", *all_frames,
                    "evaluate every frame, not only the test worlds (for datasets never trained "
                    "on)");
}

}  // namespace

void AddDetectorCommands(CLI::App& app, CommandTable& table) {
  auto options = std::make_shared<DetectorOptions>();

  CLI::App* scenes = app.add_subcommand(
      "thermal-scenes",
      "Render a small thermal training set: generated mine drifts and offices (world seeds SEED, "
      "SEED+1, ...) with 2-5 people each, seen by one FLIR A300; DIR/frames/NNNNNN.");
  scenes->add_option("--out", options->out, "output folder (created)")
      ->required()
      ->check(kNonEmptyPath);
  scenes->add_option("--worlds", options->worlds, "number of worlds (default 16)")
      ->check(kWholeNumber)
      ->check(CLI::Range(1, 100000));
  scenes
      ->add_option("--frames-per-world", options->frames_per_world,
                   "frames per world, 0.8 s apart (default 8)")
      ->check(kWholeNumber)
      ->check(CLI::Range(1, 1000));
  scenes->add_option("--seed", options->seed, "first world seed (default 1)")->check(kWholeNumber);
  AddThreadsOption(scenes, &options->threads);
  table.Add(scenes, [options] {
    const ThreadLimit limit(options->threads);
    const int n =
        eval::WriteThermalSceneDataset(options->out, options->worlds, options->frames_per_world,
                                       options->seed, ThreadCount(options->threads));
    std::printf("wrote %d frames to %s/frames\n", n, options->out.c_str());
    return 0;
  });

  CLI::App* train = app.add_subcommand(
      "train",
      "Train the thermal ROI classifiers (template, parzen, mlp, svm) on a dataset's training "
      "frames, hyper-parameters on its validation frames; MODELS/<name>.yml.gz, training.json.");
  AddDataOption(train, &options->data, "repeat to train on several together");
  train->add_option("--out", options->models, "models folder (created)")
      ->required()
      ->check(kNonEmptyPath);
  train->add_option("--seed", options->seed, "training seed (default 1)")->check(kWholeNumber);
  table.Add(train, [options] {
    std::printf("%s\n",
                eval::TrainThermalModels(options->data, options->models, options->seed).c_str());
    return 0;
  });

  CLI::App* export_rois = app.add_subcommand(
      "export-rois",
      "Write the labelled ROIs that train and eval-thermal see as one CSV table (frame, world, "
      "split, category, box, Parzen features, the peak-divided 20x48 patch), for other tools.");
  AddDataOption(export_rois, &options->data, "repeat for several, split together");
  export_rois->add_option("--out", options->out, "CSV file (written atomically)")
      ->required()
      ->check(kNonEmptyPath);
  table.Add(export_rois, [options] {
    const int n = eval::ExportThermalRois(options->data, options->out);
    std::printf("wrote %d ROIs to %s\n", n, options->out.c_str());
    return 0;
  });

  CLI::App* train_range = app.add_subcommand(
      "train-range",
      "Train the range + IR detector (docs/range_detector.md) on dataset folders with the ToF "
      "camera (and the thermal camera for shape+ir): the flying-pixel threshold on the "
      "validation worlds, the banded segment classifiers (shape, shape+ir) on the training "
      "worlds, the second layer on the validation worlds, every score on the test worlds; "
      "MODELS/range_*.yml.gz, range_training.json.");
  AddDataOption(train_range, &options->data, "repeat to train on several together");
  train_range->add_option("--out", options->models, "models folder (created)")
      ->required()
      ->check(kNonEmptyPath);
  train_range
      ->add_option("--depth-sensor", options->depth_sensors,
                   "the rig's depth camera to train on (default tof; a Kinect's models go in "
                   "MODELS/structured_light/, e.g. --depth-sensor kinect --out "
                   "assets/models/structured_light)")
      ->expected(1);
  table.Add(train_range, [options] {
    eval::RangeTrainingOptions o;
    o.data_dirs = options->data;
    o.models_dir = options->models;
    if (!options->depth_sensors.empty()) o.tof_sensor = options->depth_sensors.front();
    std::printf("%s\n", eval::TrainRangeDetector(o).dump(2).c_str());
    return 0;
  });

  CLI::App* eval_detector = app.add_subcommand(
      "eval-detector",
      "Evaluate the person detectors in 3D on dataset frames (docs/range_detector.md), with each "
      "depth camera (ToF, Kinect): the range detector with shape and shape+IR features, each by "
      "its first and both second layers, and the thermal ROI + depth fusion; detections matched "
      "to people within 0.5 m on the floor, over all people and per category (easy, tripod, "
      "sitting, occluded); AP, log-average miss rate, precision at 85 % recall, localisation "
      "error by range, the paper's claims; REPORT/summary.json, pr_<detector>.csv, report.html.");
  AddDataOption(eval_detector, &options->data, "repeat for several, split together");
  eval_detector
      ->add_option("--models", options->models,
                   "models folder: range_*.yml.gz of tofir train-range and mlp.yml.gz of tofir "
                   "train (e.g. assets/models)")
      ->required()
      ->check(kNonEmptyPath);
  eval_detector->add_option("--out", options->out, "report folder (created)")
      ->required()
      ->check(kNonEmptyPath);
  AddAllFramesFlag(eval_detector, &options->all_frames);
  eval_detector->add_option("--depth-sensor", options->depth_sensors,
                            "a depth camera of the rig to evaluate with (repeat for several; "
                            "default: every ToF camera and Kinect the frames have)");
  eval_detector->add_option("--calibration", options->calibration,
                            "a calibration.yaml (e.g. from tofir refine-calibration) whose "
                            "believed section replaces every frame's");
  table.Add(eval_detector, [options] {
    eval::RangeEvalOptions o;
    o.data_dirs = options->data;
    o.models_dir = options->models;
    o.out_dir = options->out;
    o.all_frames = options->all_frames;
    o.depth_sensors = options->depth_sensors;
    o.calibration = options->calibration;
    std::printf("%s\n", eval::EvalDetectors(o).dump(2).c_str());
    return 0;
  });

  CLI::App* eval_thermal = app.add_subcommand(
      "eval-thermal",
      "Evaluate the thermal ROI classifiers on a dataset's held-out frames: ROC (CSV, SVG), AUC, "
      "TPR at FPR 1 %/5 %, speed, segmentation comparison, stress table; REPORT/report.html.");
  AddDataOption(eval_thermal, &options->data, "repeat for several, split together");
  eval_thermal->add_option("--models", options->models, "models folder of tofir train")
      ->required()
      ->check(kNonEmptyPath);
  eval_thermal->add_option("--out", options->out, "report folder (created)")
      ->required()
      ->check(kNonEmptyPath);
  eval_thermal
      ->add_option("--stress-frames", options->stress_frames,
                   "rendered frames per stress level (default 3, 0: none)")
      ->check(kWholeNumber)
      ->check(CLI::Range(0, 1000));
  AddAllFramesFlag(eval_thermal, &options->all_frames);
  AddThreadsOption(eval_thermal, &options->threads);
  table.Add(eval_thermal, [options] {
    const ThreadLimit limit(options->threads);
    eval::ThermalEvalOptions o;
    o.data_dirs = options->data;
    o.models_dir = options->models;
    o.out_dir = options->out;
    o.stress_frames = options->stress_frames;
    o.all_frames = options->all_frames;
    o.threads = ThreadCount(options->threads);
    std::printf("%s\n", eval::EvalThermal(o).c_str());
    return 0;
  });
}

}  // namespace tofir::app
