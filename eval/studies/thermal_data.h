// Thermal frames of a dataset folder for the ROI detector's training and evaluation: what the
// detector sees (the thermal image) and, for labelling only, the ground truth (instance image,
// people in labels.json). Reads the frames/NNNNNN layout of docs/dataset.md.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace tofir::eval {

struct ThermalPersonLabel {
  int instance_id = 0;
  std::string name;
  std::string pose;
  double visible_fraction = 0;  // in the thermal camera
  int visible_pixels = 0;
};

struct ThermalFrameData {
  std::string dir;       // the frame folder
  int frame_index = 0;   // labels.json "frame" (the frame seed of datasets)
  std::string scenario;  // labels.json "scenario": the world key for held-out splits
  // DIR/manifest.json frames[].world_seed of a `tofir dataset` folder (all frames of a spec
  // share one scenario name, so the world seed tells the worlds apart); -1 without a manifest.
  int64_t world_seed = -1;
  std::string sensor;  // thermal sensor name (file prefix)
  bool relative = false;
  cv::Mat image;     // CV_32F (H x W): apparent temperature in C, or counts; NaN invalid
  cv::Mat instance;  // CV_16U ground-truth instance ids
  std::vector<ThermalPersonLabel> people;
  // "office" when the scenario name contains it, else "tunnel" (for the segmentation table).
  std::string Environment() const;
  // The world this frame was rendered in: the scenario name, plus "#<world seed>" when known.
  std::string World() const;
};

// The frame folders of a dataset (DIR/frames/*, sorted), or DIR itself when it is one frame.
// core::Error naming DIR when there are none, or none with a thermal image
// (<sensor>_cK.png or <sensor>_counts.png).
std::vector<std::string> ListThermalFrames(const std::string& dataset_dir);
// core::Error naming the file for a missing or unreadable one. Without `images` only
// labels.json is read (enough for SplitFrames).
ThermalFrameData LoadThermalFrame(const std::string& frame_dir, bool images = true);

// When DIR/manifest.json exists (a `tofir dataset` folder), sets `world_seed` of each frame from
// its frames[].world_seed, matched by frame folder name; otherwise leaves them at -1.
// core::Error naming the manifest when it is malformed or does not list a frame.
void AssignWorldSeeds(const std::string& dataset_dir, std::vector<ThermalFrameData>* frames);

// Train / validation / test split (docs/detector.md). Frames of one world are correlated, so
// whole worlds are held out. A world is a (scenario name, world seed) pair, sorted by name, then
// seed: with a manifest (`tofir dataset` output, one scenario name for all the frames of a spec)
// the world seeds are held out; without one, the scenario names. The worlds are split as
// follows: with >= 4 worlds, world i tests when
// i % 4 == 1, validates when i % 4 == 3 and trains otherwise; with 2-3 worlds, world 1 tests and
// the other frames validate when their frame seed hashes to 0 mod 4; with one world, frame seeds
// hashing to 1 mod 5 test.
enum class Split { kTrain, kValidation, kTest };
std::vector<Split> SplitFrames(const std::vector<ThermalFrameData>& frames);
const char* SplitName(Split split);

}  // namespace tofir::eval
