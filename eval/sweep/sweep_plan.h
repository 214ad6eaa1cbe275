// What `tofir sweep` runs (docs/sweep.md): one scenario, a grid over its keys and seeds. Each
// `--set KEY=V1,V2,...` is an axis of the grid; the grid is the cartesian product of the axes
// (the first --set varies slowest, the last fastest), then `--draws N` points whose `--draw`
// keys are drawn at random, then the seeds (`--repeats N`: the scenario's seed, seed+1, ...;
// or `--seeds`). Run k is one grid point, draw and seed: its scenario is a copy of the base
// with the values set at their key paths (eval/sweep/key_path.h) and `seed` replaced. Run
// indices cover the whole grid, so a shard's runs keep their numbers.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/scenario.h"
#include "eval/dataset/dataset_spec.h"
#include "eval/sweep/key_path.h"

namespace tofir::eval {

// --set KEY=V1,V2,...: values are YAML (a comma inside [..], {..} or quotes does not split).
struct SweepAxis {
  std::string key;
  std::vector<std::string> values;
  std::string text;  // as given, for messages
};
SweepAxis ParseSweepAxis(const std::string& text);

// --draw KEY=DIST: uniform:A:B | log_uniform:A:B | int_uniform:A:B | normal:MEAN:SD |
// choice:V1:V2:... (equal weights).
struct SweepDraw {
  std::string key;
  std::string text;  // as given
  bool is_choice = false;
  NumberDistribution number;
  WordDistribution choice;
};
SweepDraw ParseSweepDraw(const std::string& text);

// The settings of one run.
struct SweepRun {
  int64_t index = 0;
  int64_t point = 0;  // the grid point (the axes' values), counting draws: runs / seeds
  std::vector<std::string> values;  // one per axis, then one per draw key
  uint64_t seed = 0;
};

struct SweepPlanOptions {
  std::string scenario_file;
  std::vector<std::string> sets;   // --set, in order
  std::vector<std::string> draws;  // --draw
  int draw_count = 0;              // --draws (needed with --draw)
  int repeats = 0;                 // 0: one run per point (or one per --seeds)
  std::vector<uint64_t> seeds;     // --seeds; excludes repeats
  std::string detector;            // --detector: detector.pipeline of every copy
};

class SweepPlan {
 public:
  // Reads the base scenario and the options, and checks every grid point's scenario with the
  // scenario reader before anything runs; core::Error naming the --set (or --draw) whose value
  // it rejects, or the point whose values it rejects together.
  explicit SweepPlan(const SweepPlanOptions& options);

  const std::string& scenario_file() const { return scenario_file_; }
  const std::string& scenario_text() const { return scenario_text_; }
  const std::vector<SweepAxis>& axes() const { return axes_; }
  const std::vector<SweepDraw>& draws() const { return draws_; }
  int draw_count() const { return draw_count_; }
  const std::vector<uint64_t>& seeds() const { return seeds_; }
  const std::string& detector() const { return detector_; }
  // The axis keys, then the draw keys: the CSV's setting columns.
  std::vector<std::string> SettingKeys() const;

  int64_t PointCount() const;  // axis combinations times draws
  int64_t RunCount() const { return PointCount() * static_cast<int64_t>(seeds_.size()); }
  SweepRun Run(int64_t index) const;
  // The YAML text of a run's scenario copy.
  std::string ScenarioText(const SweepRun& run) const;
  // Every person of any grid point, in order of first appearance (the CSV's person columns).
  const std::vector<std::string>& people() const { return people_; }
  // Whether any grid point has an expect: section.
  bool has_expectations() const { return has_expectations_; }

 private:
  std::vector<std::string> DrawValues(int64_t draw) const;
  YamlDocument PointDocument(const SweepRun& run) const;
  void CheckAxisValues() const;
  void CheckPoints();

  std::string scenario_file_, scenario_text_, detector_;
  YamlDocument base_;
  std::vector<SweepAxis> axes_;
  std::vector<SweepDraw> draws_;
  int draw_count_ = 1;
  uint64_t draw_seed_ = 1;
  std::vector<uint64_t> seeds_;
  std::vector<std::string> people_;
  bool has_expectations_ = false;
};

// The scenario copy's text read as `tofir run` reads a scenario (the reader, the detector and
// expect sections); core::Error as the reader gives it.
core::Scenario ReadScenarioCopy(const std::string& text, const std::string& file_name);

// The runs of shard i of N: index % N == i, in index order.
std::vector<int64_t> ShardRuns(int64_t run_count, int shard_index, int shard_count);

}  // namespace tofir::eval
