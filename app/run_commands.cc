#include "app/run_commands.h"

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "core/paths.h"
#include "detector/person_pipeline.h"
#include "eval/run/scenario_run.h"
#include "eval/run/scenario_session.h"
#include "eval/studies/thermal_eval.h"

namespace tofir::app {
namespace {

struct RunArgs {
  std::string scenario;
  std::string out;
  double duration_s = 0;
  double rate_hz = 0;
  double fps = 10;
  bool no_previews = false;
  bool json = false;
  bool report = false;
  bool force = false;
  int threads = 0;
  std::string detector;
  std::string response;
  sensors::RenderQuality quality = sensors::RenderQuality::kStandard;
};

int Run(const RunArgs& args, bool sensor_frames) {
  const ThreadLimit limit(args.threads);
  eval::RunOptions options;
  options.out_dir = args.out;
  options.duration_s = args.duration_s;
  options.rate_hz = args.rate_hz;
  options.sensor_frames = sensor_frames;
  options.previews = !sensor_frames || !args.no_previews;
  options.preview_fps = args.fps;
  options.threads = ThreadCount(args.threads);
  options.force = args.force;
  options.detector = args.detector;
  options.response = args.response;
  options.quality = args.quality;
  const eval::RunSummary summary =
      eval::RunScenario(eval::LoadScenarioOrDefault(args.scenario), options);
  if (args.json) {
    std::printf("%s\n", summary.ToJson().dump().c_str());
  } else {
    std::printf(
        "wrote %d frames, %d collisions, events.json%s to %s (simulation %.2f s of %.2f s: "
        "%lld steps; detector: %s)\n",
        summary.frames, summary.collisions, options.previews ? " and previews" : "",
        args.out.c_str(), summary.sim_wall_s, summary.total_wall_s,
        static_cast<long long>(summary.sim_steps), summary.pipeline.c_str());
  }
  if (args.report) {
    const std::string report = eval::WriteThermalDemoReport(
        args.out, (std::filesystem::path(core::AssetsDir()) / "models").string());
    std::fprintf(stderr, "%s\n",
                 report.empty() ? "no thermal camera in the rig: no detector report"
                                : ("detector report: " + report).c_str());
  }
  return 0;
}

void AddCommonOptions(CLI::App* command, RunArgs* args) {
  AddScenarioArgument(command, &args->scenario);
  command
      ->add_option("--out", args->out,
                   "output folder: created, or a previous run's (its outputs are replaced)")
      ->required()
      ->check(kNonEmptyPath);
  command->add_flag("--force", args->force,
                    "clear a non-empty --out that is not a previous run (everything in it goes)");
  command
      ->add_option("--duration", args->duration_s,
                   "simulated seconds (default: the scenario's duration_s)")
      ->check(CLI::Range(1e-3, 86400.0));
  command->add_option("--fps", args->fps, "preview frames per second (default 10)")
      ->check(CLI::Range(0.1, 120.0));
  command->add_flag("--json", args->json, "print timings and counts as one JSON line");
  AddThreadsOption(command, &args->threads);
}

}  // namespace

void AddRunCommands(CLI::App& app, CommandTable& table) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* run = app.add_subcommand(
      "run",
      "Simulate a scenario with MuJoCo (vehicle dynamics and braking, people, collisions), "
      "render every sensor at its rate from the simulated poses and write DIR/frames/NNNNNN/, "
      "DIR/timeline.json, DIR/events.json and DIR/previews/ (docs/dataset.md).");
  AddCommonOptions(run, args.get());
  run->add_option("--rate", args->rate_hz,
                  "render every sensor at this rate in Hz instead of its own (fewer frames)")
      ->check(CLI::Range(0.01, 1000.0));
  run->add_flag("--no-previews", args->no_previews, "skip the chase/top/rig previews");
  AddQualityOption(run, &args->quality);
  run->add_option("--detector", args->detector,
                  "closed loop: the person detector that drives the vehicle, run online on "
                  "every frame (default: the scenario's detector.pipeline, else none = open "
                  "loop; docs/closed_loop.md)")
      ->check(CLI::IsMember(detector::PipelineKindNames()));
  run->add_option("--response", args->response,
                  "who answers the detector's intervention alert: the driver after "
                  "vehicle.reaction_s (warning) or the automatic brakes after 0.3 s "
                  "(intervention; default: the scenario's detector.response, else intervention)")
      ->check(CLI::IsMember({"warning", "intervention"}));
  run->add_flag("--report", args->report,
                "run the thermal ROI detector (assets/models) on the frames and write "
                "DIR/report.html (docs/detector.md)");
  table.Add(run, [args] { return Run(*args, true); });

  auto preview_args = std::make_shared<RunArgs>();
  CLI::App* preview = app.add_subcommand(
      "preview",
      "Simulate a scenario and write headless MuJoCo previews (chase, top and rig views with "
      "people, the vehicle's path and collisions marked) as DIR/previews/<view>/NNNNNN.png and "
      "DIR/previews/<view>.mp4, plus DIR/events.json.");
  AddCommonOptions(preview, preview_args.get());
  table.Add(preview, [preview_args] { return Run(*preview_args, false); });
}

}  // namespace tofir::app
