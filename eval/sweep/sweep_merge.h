// `tofir sweep merge DIR... --out DIR` (docs/sweep.md "Merging shards"): the shard folders of one
// sweep — the same manifest but for the shard, every shard i/N once — combined into one
// results.csv (rows in run-index order) and report.html, with the manifest (shard 0/1) and the
// base scenario beside them. The run folders stay where they are.
#pragma once

#include <string>
#include <vector>

namespace tofir::eval {

// core::Error (one line, naming the folder) when the folders are not the complete shards of one
// sweep: another sweep, a shard twice or missing, a run in a shard it does not belong to, a run
// no shard has finished. The output folder must be new or empty.
void MergeSweeps(const std::vector<std::string>& dirs, const std::string& out);

}  // namespace tofir::eval
