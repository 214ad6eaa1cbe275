// A whole scenario run, open loop (`tofir run`, `tofir preview`; docs/cli.md, docs/dataset.md):
// simulate with MuJoCo (sim::Simulator), render every sensor at its rate on the time line from
// the simulated PoseTrack, and write
//
//   DIR/frames/NNNNNN/     one frame folder per time-line frame (ScenarioSession::WriteFrame:
//                          labels.json, calibration.yaml, gt/*, the sensors exposing then)
//   DIR/timeline.json      every frame: index, time, sensors and their exposure windows
//   DIR/events.json        collisions, per person the minimum distance to the vehicle and the
//                          time inside the danger zone, the vehicle's braking and stop, and
//                          with a detector the closed loop's outcome (docs/closed_loop.md)
//   DIR/frames/NNNNNN/detections.json and DIR/loop_timing.json   with a detector
//   DIR/previews/<view>/NNNNNN.png and DIR/previews/<view>.mp4   chase, top and rig views
//
// Every file appears whole: events.json and timeline.json and each PNG by a temporary file and a
// rename, each MP4 as "<view>.tmp<suffix>.mp4" renamed when complete, each frame folder by a
// staging folder "NNNNNN.partial<suffix>" renamed when complete. A failed run leaves no
// outputs of an earlier run behind (they are removed at its start).
//
// The simulation runs ahead of the frames only as far as each frame's exposures need (the
// closed-loop order of docs/architecture.md). Everything is a function of the scenario and its
// seed: the same inputs give byte-identical files for any thread count.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "core/scenario.h"
#include "sensor_models/render_quality.h"

namespace tofir::eval {

struct RunOptions {
  std::string out_dir;
  double duration_s = 0;  // > 0: instead of the scenario's duration_s
  double rate_hz = 0;     // > 0: every sensor at this rate instead of its own
  bool sensor_frames = true;
  bool previews = true;
  double preview_fps = 10;
  int preview_width = 640, preview_height = 360;
  int threads = 0;
  bool progress = true;  // a progress bar on stderr
  // out_dir may be missing, empty or a previous run (it holds timeline.json or events.json, or
  // nothing but run outputs, leftovers and `tofir demo`'s world.glb), whose outputs (frames/,
  // previews/, timeline.json, events.json, report.html) and leftovers
  // (*.tmp*, *.partial*) are removed first; any other non-empty folder is refused unless force,
  // which clears it.
  bool force = false;
  // The closed loop (docs/closed_loop.md): override the scenario's detector.pipeline
  // (none | thermal | depth | fusion) and detector.response (warning | intervention).
  std::string detector;
  std::string response;
  // How hard the sensors sample their pixels (sensor_models/render_quality.h).
  sensors::RenderQuality quality = sensors::RenderQuality::kStandard;
};

struct RunSummary {
  int frames = 0;
  int64_t sim_steps = 0;
  double sim_wall_s = 0;      // building the MuJoCo model and in Simulator::AdvanceTo
  double render_wall_s = 0;   // writing sensor frames
  double preview_wall_s = 0;  // rendering and encoding previews
  double total_wall_s = 0;
  int collisions = 0;
  std::string pipeline = "none";  // the closed loop's pipeline
  nlohmann::json loop_timing;     // measured per-step wall times of the loop (empty: open loop)
  std::string video_codec;        // "mp4v" (MPEG-4 part 2) or "avc1" (H.264), "" without previews
  nlohmann::json ToJson() const;
};

RunSummary RunScenario(const core::Scenario& scenario, const RunOptions& options);

}  // namespace tofir::eval
