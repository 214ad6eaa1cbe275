#include "app/dataset_commands.h"

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "core/error.h"
#include "eval/dataset/dataset_writer.h"
#include "eval/report/contact_sheet.h"

namespace tofir::app {
namespace {

struct DatasetArgs {
  std::string source;
  int64_t frames = 0;
  std::string out;
  std::string shard = "0/1";
  bool resume = false;
  std::string sensors;
  sensors::RenderQuality quality = sensors::RenderQuality::kStandard;
  int threads = 0;
  std::vector<std::string> merge_dirs;
  std::string merge_out;
  std::string view_dir;
  int64_t view_frame = 0;
  std::string view_out;
};

std::vector<std::string> SplitList(const std::string& text) {
  std::vector<std::string> items;
  std::size_t start = 0;
  while (start <= text.size() && !text.empty()) {
    const std::size_t comma = text.find(',', start);
    const std::string item = text.substr(start, comma - start);
    if (item.empty()) throw core::Error("--sensors must be a comma-separated list of sensor names");
    items.push_back(item);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return items;
}

int RunDataset(const DatasetArgs& a) {
  if (a.source.empty()) throw core::Error("tofir dataset needs SCENARIO_OR_SPEC (or: merge)");
  if (a.frames <= 0) throw core::Error("tofir dataset needs --frames N (N >= 1)");
  if (a.out.empty()) throw core::Error("tofir dataset needs --out DIR");
  const ThreadLimit limit(a.threads);
  eval::DatasetOptions o;
  o.source = a.source;
  o.frames = a.frames;
  o.out = a.out;
  ParseShard(a.shard, &o.shard_index, &o.shard_count);
  o.resume = a.resume;
  o.sensors = SplitList(a.sensors);
  o.quality = a.quality;
  o.threads = ThreadCount(a.threads);
  const eval::DatasetSummary summary = eval::WriteDataset(o);
  std::printf("%s\n", summary.ToJson().dump(2).c_str());
  return 0;
}

int RunMerge(const DatasetArgs& a) {
  eval::MergeDatasets(a.merge_dirs, a.merge_out);
  std::printf("merged %zu shard(s) into %s\n", a.merge_dirs.size(), a.merge_out.c_str());
  return 0;
}

int RunView(const DatasetArgs& a) {
  MakeParentFolder(a.view_out);
  eval::WriteContactSheet(a.view_dir, a.view_frame, a.view_out);
  std::printf("wrote %s\n", a.view_out.c_str());
  return 0;
}

}  // namespace

void AddDatasetCommands(CLI::App& app, CommandTable& table) {
  auto args = std::make_shared<DatasetArgs>();

  CLI::App* dataset = app.add_subcommand(
      "dataset",
      "Render a labelled dataset of a scenario or dataset spec into DIR (manifest.json, "
      "calibration.yaml, coco_<sensor>.json, frames/NNNNNN/; docs/dataset.md). Frames are "
      "independent and seeded by index: --shard i/N writes every N-th, --resume completes an "
      "interrupted run. SCENARIO_OR_SPEC, --frames and --out are required (not for the merge and "
      "view subcommands).");
  dataset->require_subcommand(0, 1);
  dataset
      ->add_option("SCENARIO_OR_SPEC", args->source,
                   "(required) scenario or dataset spec YAML file")
      ->check(kNonEmptyPath);
  dataset
      ->add_option("--frames", args->frames, "(required) frames in the whole dataset (all shards)")
      ->check(kWholeNumber)
      ->check(CLI::Range(int64_t{1}, int64_t{100000000}));
  dataset
      ->add_option("--out", args->out,
                   "(required) output folder (created; must be empty unless --resume)")
      ->check(kNonEmptyPath);
  dataset->add_option("--shard", args->shard, "write frames k with k % N == i (default 0/1)");
  dataset->add_flag("--resume", args->resume,
                    "keep the frames whose files match their checksums, redo the rest");
  dataset->add_option("--sensors", args->sensors,
                      "comma-separated rig sensors to write (default: all), e.g. tof,thermal");
  AddQualityOption(dataset, &args->quality);
  AddThreadsOption(dataset, &args->threads);

  CLI::App* merge = dataset->add_subcommand(
      "merge", "Merge the shard folders of one dataset into a new folder (checks checksums).");
  merge->add_option("DIR", args->merge_dirs, "shard folders")->required()->check(kNonEmptyPath);
  merge->add_option("--out", args->merge_out, "output folder (must not exist or be empty)")
      ->required()
      ->check(kNonEmptyPath);

  CLI::App* view = app.add_subcommand(
      "view",
      "Write a contact sheet of one dataset frame: colour-mapped distance, thermal, amplitude "
      "and Kinect depth, instance and class masks, person boxes.");
  view->add_option("DIR", args->view_dir, "dataset folder")->required()->check(kNonEmptyPath);
  view->add_option("--frame", args->view_frame, "frame index (default 0)")
      ->check(kWholeNumber)
      ->check(CLI::Range(int64_t{0}, int64_t{100000000}));
  view->add_option("--out", args->view_out, "output PNG")->required()->check(kNonEmptyPath);

  // merge before dataset: a parsed `dataset merge` has its parent parsed too.
  table.Add(merge, [args] { return RunMerge(*args); });
  table.Add(dataset, [args] { return RunDataset(*args); });
  table.Add(view, [args] { return RunView(*args); });
}

}  // namespace tofir::app
