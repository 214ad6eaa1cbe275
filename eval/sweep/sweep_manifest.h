// sweep.json (docs/sweep.md "Files"): what a sweep folder holds — the scenario's SHA-256, the
// --set and --draw options, the seeds, the detector, the run count and the shard. `--resume`
// continues only the same sweep and shard; `tofir sweep merge` combines shards of one sweep.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "eval/sweep/sweep_plan.h"

namespace tofir::eval {

struct SweepManifest {
  std::string tofir_version;
  std::string scenario;  // the file given (information only)
  std::string scenario_sha256;
  std::vector<std::string> sets, draws;  // the options as given
  int draw_count = 0;
  std::vector<uint64_t> seeds;
  std::string detector;
  int64_t runs = 0;
  int shard_index = 0, shard_count = 1;

  nlohmann::json ToJson() const;
  // core::Error naming `file` when a key is missing or of the wrong type.
  static SweepManifest FromJson(const nlohmann::json& j, const std::string& file);
  // What makes `other` a different sweep (the shard aside): "" when none, else e.g. "the --set
  // options".
  std::string DifferenceFrom(const SweepManifest& other) const;
  std::string Shard() const;  // "i/N"
};

SweepManifest ManifestOf(const SweepPlan& plan, const SweepPlanOptions& options, int shard_index,
                         int shard_count);
// DIR/sweep.json; core::Error naming it when it is missing or not a sweep manifest.
SweepManifest ReadSweepManifest(const std::string& dir);
// The plan options of a manifest, with `scenario_file` the sweep folder's scenario copy.
SweepPlanOptions PlanOptionsOf(const SweepManifest& manifest, const std::string& scenario_file);

}  // namespace tofir::eval
