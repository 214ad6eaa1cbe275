// The files of a sweep folder (docs/sweep.md "Files"):
//   DIR/sweep.json        the manifest (eval/sweep/sweep_manifest.h)
//   DIR/scenario.yaml     the base scenario as given
//   DIR/runs/NNNNN.yaml   run NNNNN's scenario copy (the run index over the whole grid)
//   DIR/runs/NNNNN/       its `tofir run` folder (events.json, timeline.json, frames/)
//   DIR/runs/NNNNN.log    its output
//   DIR/results.csv, DIR/report.html
// A run is complete when its folder has an events.json (written last and atomically by
// `tofir run`) and its copy is the one the sweep would write now. A copy is only rewritten after
// the run's old events.json is removed, so an events.json always belongs to the copy beside it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "eval/sweep/sweep_manifest.h"

namespace tofir::eval {

class SweepFolder {
 public:
  SweepFolder(std::string dir, int64_t run_count);

  const std::string& dir() const { return dir_; }
  std::string File(const std::string& name) const;  // DIR/name
  std::string RunDir(int64_t index) const;
  std::string CopyFile(int64_t index) const;
  std::string LogFile(int64_t index) const;

  // Readies DIR for the sweep: a new or empty folder gets the manifest and the base scenario;
  // with `resume` a folder of the same sweep and shard is kept. core::Error naming DIR when it
  // holds anything else (without --resume: anything at all).
  void Prepare(const SweepManifest& manifest, const std::string& scenario_text, bool resume) const;
  bool RunComplete(int64_t index, const std::string& copy_text) const;
  // Writes a run's copy for a new run (an older run's events.json goes first).
  void WriteCopy(int64_t index, const std::string& copy_text) const;
  // A finished run's events.json; none, with `why`, when it is missing or not JSON.
  std::optional<nlohmann::json> ReadEvents(int64_t index, std::string* why) const;

 private:
  std::string dir_;
  int digits_ = 5;  // of the run names
};

}  // namespace tofir::eval
