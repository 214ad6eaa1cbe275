#include "app/sweep_commands.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "app/child_runs.h"
#include "core/error.h"
#include "core/progress.h"
#include "detector/person_pipeline.h"
#include "eval/sweep/csv_table.h"
#include "eval/sweep/sweep_folder.h"
#include "eval/sweep/sweep_merge.h"
#include "eval/sweep/sweep_plan.h"
#include "eval/sweep/sweep_report.h"
#include "eval/sweep/sweep_results.h"
#include "eval/testing/run_metrics.h"
#include "io/atomic_file.h"

namespace tofir::app {
namespace {

struct SweepArgs {
  std::string scenario;
  std::vector<std::string> sets, draws;
  int draw_count = 0;
  int repeats = 0;
  std::vector<uint64_t> seeds;
  std::string shard = "0/1";
  bool resume = false;
  int jobs = 0;
  int threads = 0;
  std::string detector;
  std::string out;
  std::vector<std::string> merge_dirs;
  std::string merge_out;
};

eval::SweepPlanOptions PlanOptions(const SweepArgs& a) {
  eval::SweepPlanOptions o;
  o.scenario_file = a.scenario;
  o.sets = a.sets;
  o.draws = a.draws;
  o.draw_count = a.draw_count;
  o.repeats = a.repeats;
  o.seeds = a.seeds;
  o.detector = a.detector;
  return o;
}

// A finished run in a few words, and whether it failed (no events.json).
struct RunOutcome {
  bool failed = false;
  std::string text;
};

// The runs of this shard, written out as the sweep goes: rows in run-index order, the CSV
// rewritten atomically after each run so that a killed sweep leaves a valid one.
class ResultsFile {
 public:
  ResultsFile(const eval::SweepPlan& plan, const eval::SweepFolder& folder)
      : plan_(plan), folder_(folder), header_(eval::ResultColumns(plan)) {}
  // Records run `index` (from its events.json, or the error), rewrites results.csv and returns
  // the run's outcome.
  RunOutcome Record(int64_t index, const std::string& error) {
    const RunOutcome outcome = Add(index, error);
    Write();
    return outcome;
  }
  // Records run `index` without writing (the runs a --resume keeps, written once together).
  RunOutcome Add(int64_t index, const std::string& error) {
    const eval::SweepRun run = plan_.Run(index);
    std::string why;
    std::optional<nlohmann::json> events;
    if (error.empty()) events = folder_.ReadEvents(index, &why);
    const core::Scenario copy =
        eval::ReadScenarioCopy(plan_.ScenarioText(run), folder_.CopyFile(index));
    const eval::CsvRecord& row = rows_[index] = eval::ResultRow(
        plan_, run, events ? &*events : nullptr, copy, events || !error.empty() ? error : why);
    return Outcome(row);
  }
  void Write() const { io::WriteFileAtomic(folder_.File("results.csv"), eval::CsvText(Table())); }
  eval::CsvTable Table() const {
    eval::CsvTable table;
    table.header = header_;
    for (const auto& [k, row] : rows_) table.rows.push_back(row);
    return table;
  }

 private:
  RunOutcome Outcome(const eval::CsvRecord& row) const {
    const auto field = [&](const char* column) {
      const auto it = std::find(header_.begin(), header_.end(), column);
      return it == header_.end() ? std::string() : row[it - header_.begin()];
    };
    if (!field("error").empty()) return {true, "FAILED: " + field("error")};
    char text[96];
    if (field("collision") == "true") {
      std::snprintf(text, sizeof text, "collision at %.1f km/h",
                    std::strtod(field("impact_speed_kmh").c_str(), nullptr));
    } else {
      std::snprintf(text, sizeof text, "no collision, closest %.2f m",
                    std::strtod(field("min_distance_m").c_str(), nullptr));
    }
    return {false, text + (field("expect").empty() ? "" : ", expect " + field("expect"))};
  }

  const eval::SweepPlan& plan_;
  const eval::SweepFolder& folder_;
  const eval::CsvRecord header_;
  std::map<int64_t, eval::CsvRecord> rows_;
};

std::string Settings(const eval::SweepPlan& plan, const eval::SweepRun& run) {
  std::string text;
  const std::vector<std::string> keys = plan.SettingKeys();
  for (std::size_t k = 0; k < keys.size(); ++k) text += keys[k] + "=" + run.values[k] + " ";
  return text + "seed=" + std::to_string(run.seed);
}

// This shard's runs still to do: with --resume a complete run is kept (and recorded), the
// others get their scenario copy.
std::vector<int64_t> ReadyRuns(const eval::SweepPlan& plan, const eval::SweepFolder& folder,
                               const std::vector<int64_t>& shard_runs, bool resume,
                               ResultsFile* results) {
  std::vector<int64_t> pending;
  for (int64_t k : shard_runs) {
    const std::string copy = plan.ScenarioText(plan.Run(k));
    if (resume && folder.RunComplete(k, copy)) {
      results->Add(k, "");
      continue;
    }
    folder.WriteCopy(k, copy);
    pending.push_back(k);
  }
  results->Write();
  return pending;
}

std::vector<ChildRun> ChildRunsOf(const eval::SweepFolder& folder, const std::vector<int64_t>& runs,
                                  int threads) {
  std::vector<ChildRun> children;
  for (int64_t k : runs) {
    ChildRun child;
    child.args = {"run",       folder.CopyFile(k),     "--out", folder.RunDir(k), "--no-previews",
                  "--threads", std::to_string(threads)};
    child.log_file = folder.LogFile(k);
    children.push_back(child);
  }
  return children;
}

// "[3/6] run 2 (settings): outcome (215.5 s) · 26 runs/h, ETA 7:01" on stderr.
void PrintFinished(const eval::SweepPlan& plan, int64_t run, const RunOutcome& outcome,
                   double wall_s, const core::Progress& progress, std::size_t total) {
  const double rate = progress.Rate();
  const double left = static_cast<double>(total) - static_cast<double>(progress.done());
  std::fprintf(stderr, "tofir sweep: [%lld/%zu] run %lld (%s): %s (%.1f s) · %.0f runs/h, ETA %s\n",
               static_cast<long long>(progress.done()), total, static_cast<long long>(run),
               Settings(plan, plan.Run(run)).c_str(), outcome.text.c_str(), wall_s, rate * 3600,
               core::FormatDuration(rate > 0 ? left / rate : 0).c_str());
}

int Sweep(const SweepArgs& args) {
  if (args.scenario.empty()) throw core::Error("tofir sweep needs SCENARIO (or: merge)");
  if (args.out.empty()) throw core::Error("tofir sweep needs --out DIR");
  // Every grid point is read and checked before anything runs or is written.
  const eval::SweepPlanOptions options = PlanOptions(args);
  const eval::SweepPlan plan(options);
  int shard_index = 0, shard_count = 1;
  ParseShard(args.shard, &shard_index, &shard_count);
  const eval::SweepFolder folder(args.out, plan.RunCount());
  folder.Prepare(eval::ManifestOf(plan, options, shard_index, shard_count), plan.scenario_text(),
                 args.resume);

  // This shard's runs, the complete ones kept with --resume.
  ResultsFile results(plan, folder);
  const std::vector<int64_t> shard_runs =
      eval::ShardRuns(plan.RunCount(), shard_index, shard_count);
  const std::vector<int64_t> pending = ReadyRuns(plan, folder, shard_runs, args.resume, &results);
  const ChildSlots slots = ShareCores(args.jobs, args.threads, pending.size());
  const std::vector<ChildRun> children = ChildRunsOf(folder, pending, slots.threads);
  const std::size_t kept = shard_runs.size() - pending.size();
  std::fprintf(stderr,
               "tofir sweep: %lld runs in the grid, shard %s: %zu to run (%zu complete), %d at a "
               "time, %d thread%s each, in %s\n",
               static_cast<long long>(plan.RunCount()), args.shard.c_str(), pending.size(), kept,
               slots.jobs, slots.threads, slots.threads == 1 ? "" : "s", args.out.c_str());

  // The runs, a line each as they finish.
  core::Progress progress("tofir sweep", static_cast<int64_t>(pending.size()), "runs", nullptr);
  int failed = 0;
  RunChildren(children, slots.jobs, [&](std::size_t i, const ChildOutcome& child) {
    const RunOutcome outcome = results.Record(pending[i], FailureOf(child, children[i].log_file));
    failed += outcome.failed;
    progress.Advance();
    PrintFinished(plan, pending[i], outcome, child.wall_s, progress, pending.size());
  });
  progress.Finish();
  eval::WriteSweepReport(plan, results.Table(), folder.File("report.html"));
  std::printf("%zu runs (%zu kept, %d failed): %s, %s\n", shard_runs.size(), kept, failed,
              folder.File("results.csv").c_str(), folder.File("report.html").c_str());
  return failed == 0 ? 0 : 1;
}

int Merge(const SweepArgs& args) {
  eval::MergeSweeps(args.merge_dirs, args.merge_out);
  std::printf("merged %zu shard(s) into %s\n", args.merge_dirs.size(), args.merge_out.c_str());
  return 0;
}

}  // namespace

void AddSweepCommands(CLI::App& app, CommandTable& table) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* sweep = app.add_subcommand(
      "sweep",
      "Run a grid over a scenario's keys and seeds: every --set KEY=V1,V2,... combination (and "
      "--draws random points), each seed, as a `tofir run` child in DIR/runs/NNNNN/, with "
      "DIR/results.csv (one row per run) and DIR/report.html (impact-speed grid, range at the "
      "first confirmed track vs d_req, collision rate; docs/sweep.md). SCENARIO and --out are "
      "required (not for merge).");
  sweep->require_subcommand(0, 1);
  sweep->add_option("SCENARIO", args->scenario, "(required) the scenario YAML file")
      ->check(kNonEmptyPath);
  sweep
      ->add_option("--set", args->sets,
                   "KEY=V1,V2,...: a grid axis; KEY a key path such as vehicle.speed_mps or "
                   "media[0].visibility_m, each value YAML (repeat --set for more axes)")
      ->allow_extra_args(false);
  sweep
      ->add_option("--draw", args->draws,
                   "KEY=uniform:A:B | log_uniform:A:B | int_uniform:A:B | normal:MEAN:SD | "
                   "choice:V1:V2:...: a key drawn at random at each of --draws points")
      ->allow_extra_args(false);
  sweep->add_option("--draws", args->draw_count, "random points of the --draw keys")
      ->check(kWholeNumber)
      ->check(CLI::Range(1, 1000000));
  auto* repeats =
      sweep
          ->add_option(
              "--repeats", args->repeats,
              "runs per grid point, with seeds seed, seed+1, ... (the scenario's seed first)")
          ->check(kWholeNumber)
          ->check(CLI::Range(1, 100000));
  sweep->add_option("--seeds", args->seeds, "runs per grid point with these seeds, e.g. 1,2,3")
      ->delimiter(',')
      ->check(kWholeNumber)
      ->excludes(repeats);
  sweep->add_option("--shard", args->shard, "run the runs k with k % N == i (default 0/1)");
  sweep->add_flag("--resume", args->resume,
                  "keep the runs of this sweep whose folder has a complete events.json, run the "
                  "rest");
  sweep->add_option("--jobs", args->jobs, "runs at once (default: one per core)")
      ->check(kWholeNumber)
      ->check(CLI::Range(1, 256));
  sweep
      ->add_option("--threads", args->threads, "worker threads of each run (default: cores / jobs)")
      ->check(kWholeNumber)
      ->check(CLI::Range(1, 1024));
  sweep
      ->add_option("--detector", args->detector, "run every grid point with this detector.pipeline")
      ->check(CLI::IsMember(detector::PipelineKindNames()));
  sweep
      ->add_option("--out", args->out,
                   "(required) the sweep folder (created; must be empty unless --resume)")
      ->check(kNonEmptyPath);

  CLI::App* merge = sweep->add_subcommand(
      "merge",
      "Combine the shard folders of one sweep into DIR/results.csv and DIR/report.html (checks "
      "that they are the same sweep and every run is there once).");
  merge->add_option("DIR", args->merge_dirs, "shard folders")->required()->check(kNonEmptyPath);
  merge->add_option("--out", args->merge_out, "output folder (must not exist or be empty)")
      ->required()
      ->check(kNonEmptyPath);

  // merge before sweep: a parsed `sweep merge` has its parent parsed too.
  table.Add(merge, [args] { return Merge(*args); });
  table.Add(sweep, [args] { return Sweep(*args); });
}

}  // namespace tofir::app
