#include "app/export_commands.h"

#include <cstdio>
#include <memory>
#include <string>

#include "eval/export/mcap_export.h"

namespace tofir::app {
namespace {

struct ExportArgs {
  std::string dir;
  std::string out;
  eval::McapExportOptions options;
};

int ExportMcap(const ExportArgs& args) {
  const eval::McapExportSummary s = eval::ExportMcap(args.dir, args.out, args.options);
  uint64_t messages = 0;
  for (const auto& [topic, count] : s.messages) messages += count;
  std::printf("wrote %s: %llu messages on %zu topics from %lld %s frames, %.1f MB\n",
              args.out.c_str(), static_cast<unsigned long long>(messages), s.messages.size(),
              static_cast<long long>(s.frames), s.kind.c_str(), s.bytes / 1e6);
  for (const auto& [topic, count] : s.messages) {
    std::printf("  %-28s %6llu\n", topic.c_str(), static_cast<unsigned long long>(count));
  }
  return 0;
}

}  // namespace

void AddExportCommands(CLI::App& app, CommandTable& table) {
  auto args = std::make_shared<ExportArgs>();
  CLI::App* mcap = app.add_subcommand(
      "export-mcap",
      "Export a `tofir run` or `tofir dataset` folder as ROS 2 messages (CDR) in one MCAP file "
      "for Foxglove and ros2 bag: images, camera_info, point clouds, /tf_static, /tf, /odom, "
      "ground truth and detections, stamped with simulation time (docs/ros.md).");
  mcap->add_option("dir", args->dir, "a `tofir run` or `tofir dataset` output folder")
      ->required()
      ->check(kNonEmptyPath);
  mcap->add_option("--out", args->out, "output .mcap file (written whole, folders created)")
      ->required()
      ->check(kNonEmptyPath);
  mcap->add_flag("--gt-images", args->options.ground_truth_images,
                 "also export the ground-truth images gt/<sensor>_*.png as /<sensor>/gt/<product>");
  table.Add(mcap, [args] { return ExportMcap(*args); });
}

}  // namespace tofir::app
