// `tofir export-mcap`: a run or dataset folder as one MCAP file of ROS 2 messages (CDR), the
// topics, types, frames and stamps of docs/ros.md.
#pragma once

#include <cstdint>
#include <map>
#include <string>

namespace tofir::eval {

struct McapExportOptions {
  bool ground_truth_images = false;  // also gt/<sensor>_*.png as /<sensor>/gt/<product>
};

struct McapExportSummary {
  std::string kind;  // "run" or "dataset"
  int64_t frames = 0;
  std::map<std::string, uint64_t> messages;  // per topic
  uint64_t bytes = 0;                        // the file's size
};

// Reads `dir` (eval/export/export_source.h) and writes `out` atomically; core::Error naming the
// file at fault.
McapExportSummary ExportMcap(const std::string& dir, const std::string& out,
                             const McapExportOptions& options);

}  // namespace tofir::eval
