// `tofir dataset` and `tofir dataset merge` (docs/dataset.md): renders the frames of a scenario
// or dataset spec into DIR/frames/NNNNNN/, with DIR/calibration.yaml, DIR/coco_<sensor>.json and
// DIR/manifest.json, every file written atomically.
//
// Crash safety: each frame folder appears whole (staging + rename, eval/run/scenario_session.h);
// its record (checksums) is then written atomically to DIR/.tofir-run/records/; the COCO files and
// the manifest are assembled from the records at the end, and DIR/.tofir-run is removed last.
// `resume` keeps the frames whose files match their record (or the manifest), removes stale
// staging folders and temporary files, and redoes the rest, so a killed run that is resumed ends
// byte-identical to one that was never interrupted. A run holds an exclusive flock on
// DIR/.tofir-run/lock throughout; a second run into DIR fails at once (core::Error).
//
// Cost: the shard's frames are drawn up front and rendered grouped by world seed, so each world
// the shard uses is built once (and no other); each frame only rebuilds its people
// (ScenarioSession::ReplaceDynamic). Up to kMaxCachedWorlds sessions are kept.
#pragma once

#include <cstdint>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "sensor_models/render_quality.h"

namespace tofir::eval {

constexpr int kMaxCachedWorlds = 4;

struct DatasetOptions {
  std::string source;  // scenario or dataset spec file
  int64_t frames = 0;  // frames of the whole dataset (all shards)
  std::string out;
  int shard_index = 0, shard_count = 1;  // this run writes frames k with k % count == index
  bool resume = false;
  std::vector<std::string> sensors;  // rig sensors to write; empty: all
  // How hard the sensors sample their pixels (sensor_models/render_quality.h).
  sensors::RenderQuality quality = sensors::RenderQuality::kStandard;
  int threads = 0;               // <= 0: all cores
  std::FILE* progress = stderr;  // nullptr: silent
};

// What a run did and where its time went: wall seconds of each stage of the frames written, and
// (cpu_*) CPU seconds of the threads that encode, hash and write the files, summed over them.
struct DatasetSummary {
  std::string out;
  int64_t frames_written = 0, frames_skipped = 0;
  double seconds = 0;   // the whole command
  double build_s = 0;   // building worlds and BVHs (sessions)
  double frames_s = 0;  // ScenarioSession::WriteFrame, i.e. the stages below:
  std::map<std::string, double> ground_truth_s;  // per sensor: ground-truth camera and images
  std::map<std::string, double> render_s;        // per sensor: measurement model and images
  double labels_s = 0;                           // labels.json and calibration.yaml contents
  double files_s = 0;        // encoding, hashing and writing the files, in parallel:
  double cpu_encode_s = 0;   //   PNG encoding
  double cpu_hash_s = 0;     //   SHA-256 of the bytes written
  double cpu_write_s = 0;    //   file writes (temporary file + rename), records too
  double record_s = 0;       // the frame's record (.tofir-run/records)
  double finish_s = 0;       // COCO files and manifest
  uint64_t frame_bytes = 0;  // of the frames written

  nlohmann::json ToJson() const;
};

DatasetSummary WriteDataset(const DatasetOptions& options);

// Merges the shards of one dataset (the folders of `tofir dataset --shard i/N` runs) into `out`,
// which must not exist or be empty; checks every shard against its manifest. The merged manifest
// equals that of one run writing every frame.
void MergeDatasets(const std::vector<std::string>& shards, const std::string& out);

}  // namespace tofir::eval
