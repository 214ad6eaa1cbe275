// The frames of a dataset folder, whatever the sensor, and their split into train, validation
// and test by world: what the thermal (eval/studies/thermal_data.h) and the range
// (eval/studies/range_data.h) detectors' training and evaluation share. Reads the
// frames/NNNNNN layout of docs/dataset.md.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>
#include <opencv2/core.hpp>

namespace tofir::eval {

// What tells a frame's world apart (labels.json, manifest.json).
struct DatasetFrame {
  std::string dir;       // the frame folder
  int frame_index = 0;   // labels.json "frame" (the frame seed of datasets)
  std::string scenario;  // labels.json "scenario": the world key for held-out splits
  // DIR/manifest.json frames[].world_seed of a `tofir dataset` folder (all frames of a spec
  // share one scenario name, so the world seed tells the worlds apart); -1 without a manifest.
  int64_t world_seed = -1;
  // The world this frame was rendered in: the scenario name, plus "#<world seed>" when known.
  std::string World() const;
};

// The frame folders of a dataset (DIR/frames/* holding labels.json, sorted), or DIR itself when
// it is one frame. core::Error naming DIR when it is not a folder or holds no frame.
std::vector<std::string> ListFrameDirs(const std::string& dataset_dir);

// The frame's labels.json: its frame index and scenario (world_seed stays -1); the parsed file
// into *labels when given, for the caller's own keys. core::Error naming the file when it is
// missing or malformed.
DatasetFrame ReadDatasetFrame(const std::string& frame_dir, nlohmann::json* labels = nullptr);

// A 16-bit single-channel PNG of a frame (CV_16U); core::Error naming the file when it is
// missing or of another kind.
cv::Mat ReadFramePng16(const std::string& path);

// When DIR/manifest.json exists (a `tofir dataset` folder), sets `world_seed` of each frame from
// its frames[].world_seed, matched by frame folder name; otherwise leaves them at -1.
// core::Error naming the manifest when it is malformed or does not list a frame.
void AssignWorldSeeds(const std::string& dataset_dir, std::vector<DatasetFrame>* frames);

// Train / validation / test split (docs/detector.md). Frames of one world are correlated, so
// whole worlds are held out. A world is a (scenario name, world seed) pair, sorted by name, then
// seed: with a manifest (`tofir dataset` output, one scenario name for all the frames of a spec)
// the world seeds are held out; without one, the scenario names. The worlds are split as
// follows: with >= 4 worlds, world i tests when
// i % 4 == 1, validates when i % 4 == 3 and trains otherwise; with 2-3 worlds, world 1 tests and
// the other frames validate when their frame seed hashes to 0 mod 4; with one world, frame seeds
// hashing to 1 mod 5 test.
enum class Split { kTrain, kValidation, kTest };
std::vector<Split> SplitFrames(const std::vector<DatasetFrame>& frames);
const char* SplitName(Split split);

// The frame folders of a detector's dataset folder (e.g. ListThermalFrames).
using FrameLister = std::function<std::vector<std::string>(const std::string& dataset_dir)>;
// Frame folders and their split, for one or several dataset folders (their frames together,
// split as one set: worlds are (scenario name, world seed) pairs, so folders rendered from
// different specs or scenarios keep their worlds apart); labels.json and, for `tofir dataset`
// folders, manifest.json world seeds. `worlds`, when given, gets each frame's World().
void ReadDatasetSplit(const std::vector<std::string>& data_dirs, const FrameLister& list_frames,
                      std::vector<std::string>* dirs, std::vector<Split>* split,
                      std::vector<std::string>* worlds = nullptr);

}  // namespace tofir::eval
