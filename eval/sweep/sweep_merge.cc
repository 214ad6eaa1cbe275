#include "eval/sweep/sweep_merge.h"

#include <filesystem>
#include <map>
#include <set>

#include "core/error.h"
#include "eval/sweep/csv_table.h"
#include "eval/sweep/sweep_folder.h"
#include "eval/sweep/sweep_report.h"
#include "eval/sweep/sweep_results.h"
#include "io/atomic_file.h"
#include "io/folders.h"
#include "io/sha256.h"

namespace tofir::eval {
namespace {

namespace fs = std::filesystem;

// The manifests of the folders, checked to be the shards of one sweep, each once.
std::vector<SweepManifest> ReadShardManifests(const std::vector<std::string>& dirs) {
  std::vector<SweepManifest> manifests;
  std::set<int> shards;
  for (const std::string& dir : dirs) {
    SweepManifest m = ReadSweepManifest(dir);
    const core::Location where{dir, 0, 0};
    if (!manifests.empty()) {
      const std::string difference = m.DifferenceFrom(manifests.front());
      if (!difference.empty()) {
        throw core::Error(where,
                          "is another sweep than " + dirs.front() + " (" + difference + " differ)");
      }
      if (m.shard_count != manifests.front().shard_count) {
        throw core::Error(where, "is shard " + m.Shard() + ", " + dirs.front() + " shard " +
                                     manifests.front().Shard());
      }
    }
    if (!shards.insert(m.shard_index).second) {
      throw core::Error(where, "is shard " + m.Shard() + " again");
    }
    manifests.push_back(m);
  }
  return manifests;
}

}  // namespace

void MergeSweeps(const std::vector<std::string>& dirs, const std::string& out) {
  if (dirs.empty()) throw core::Error("tofir sweep merge needs shard folders");
  const std::vector<SweepManifest> manifests = ReadShardManifests(dirs);
  const SweepManifest& first = manifests.front();

  // Every run once, from the shard it belongs to.
  CsvTable merged;
  std::map<int64_t, CsvRecord> rows;
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    const std::string file = (fs::path(dirs[i]) / "results.csv").string();
    CsvTable shard = ParseCsv(io::ReadFileText(file), file);
    if (i == 0) merged.header = shard.header;
    if (shard.header != merged.header) {
      throw core::Error(core::Location{file, 1, 0}, "has other columns than the first shard's");
    }
    for (CsvRecord& row : shard.rows) {
      const int64_t k = RowRunIndex(row, file);
      if (k >= first.runs || k % manifests[i].shard_count != manifests[i].shard_index) {
        throw core::Error(
            core::Location{file, 0, 0},
            "has run " + std::to_string(k) + ", which is not in shard " + manifests[i].Shard());
      }
      if (!rows.emplace(k, std::move(row)).second) {
        throw core::Error(core::Location{file, 0, 0}, "has run " + std::to_string(k) + " twice");
      }
    }
  }
  for (int64_t k = 0; k < first.runs; ++k) {
    if (rows.count(k)) continue;
    const std::string shard =
        std::to_string(k % first.shard_count) + "/" + std::to_string(first.shard_count);
    throw core::Error("run " + std::to_string(k) + " is in none of the shards given (shard " +
                      shard + " is missing or has not finished: tofir sweep --resume there)");
  }
  for (auto& [k, row] : rows) merged.rows.push_back(std::move(row));

  // The plan again, from the first shard's copy of the scenario.
  const std::string scenario = (fs::path(dirs.front()) / "scenario.yaml").string();
  const std::string scenario_text = io::ReadFileText(scenario);
  if (io::Sha256Hex(scenario_text) != first.scenario_sha256) {
    throw core::Error(core::Location{scenario, 0, 0},
                      "is not the scenario of sweep.json (SHA-256)");
  }
  const SweepPlan plan(PlanOptionsOf(first, scenario));
  std::error_code ec;
  if (fs::exists(out, ec) && !io::IsEmptyFolder(out)) {
    throw core::Error(core::Location{out, 0, 0}, "--out must be a new or empty folder");
  }
  SweepManifest whole = first;
  whole.shard_index = 0;
  whole.shard_count = 1;
  const SweepFolder folder(out, first.runs);
  folder.Prepare(whole, scenario_text, false);
  io::WriteFileAtomic(folder.File("results.csv"), CsvText(merged));
  WriteSweepReport(plan, merged, folder.File("report.html"));
}

}  // namespace tofir::eval
