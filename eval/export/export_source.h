// What `tofir export-mcap` reads: the frames of a `tofir run` folder (timeline.json,
// frames/NNNNNN/) or of a `tofir dataset` folder (manifest.json, frames/NNNNNN/), each with its
// simulation time and, in a run, when each sensor's exposure began.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace tofir::eval {

struct ExportFrame {
  int64_t index = 0;
  std::string dir;  // the frame folder
  double time_s = 0;
  // sensor -> exposure start in s (runs: timeline.json); a sensor not listed uses time_s.
  std::map<std::string, double> exposure_start_s;
};

struct ExportSource {
  enum class Kind { kRun, kDataset };
  Kind kind = Kind::kRun;
  std::string dir;
  std::vector<ExportFrame> frames;  // in the order they play: runs by time, datasets by index
};

// core::Error naming DIR when it is neither a run (timeline.json) nor a dataset (manifest.json),
// has no frames, or a listed frame folder is missing; malformed JSON names its file.
ExportSource ReadExportSource(const std::string& dir);

}  // namespace tofir::eval
