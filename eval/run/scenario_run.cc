#include "eval/run/scenario_run.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>

#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "core/error.h"
#include "core/limits.h"
#include "core/paths.h"
#include "core/progress.h"
#include "eval/dataset/dataset_manifest.h"
#include "eval/dataset/labels.h"
#include "eval/run/loop_driver.h"
#include "eval/run/scenario_session.h"
#include "io/atomic_file.h"
#include "io/png_io.h"
#include "io/sha256.h"
#include "sensor_models/sensor.h"
#include "sim/previews.h"
#include "sim/simulator.h"
#include "sim/timeline.h"

namespace tofir::eval {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

nlohmann::json Vec(const core::Vec3& v) { return {v.x(), v.y(), v.z()}; }

// Each rig sensor's exposure timing (sensors::Sensor::ExposureWindows: the ToF's four buckets).
std::vector<sim::SensorTiming> SensorTimings(const sensors::Rig& rig, double rate_override_hz) {
  std::vector<sim::SensorTiming> timings;
  for (int i = 0; i < rig.size(); ++i) {
    const core::SensorCalibration& c = rig.calibration().sensors[i];
    sim::SensorTiming t;
    t.name = c.name;
    t.rate_hz = rate_override_hz > 0 ? rate_override_hz : c.rate_hz;
    t.time_offset_s = c.time_offset_s;
    // The sensor's exposure windows (the ToF's four buckets); the default single window for
    // types without a measurement model.
    const std::unique_ptr<sensors::Sensor> sensor = sensors::MakeSensor(rig.presets()[i], {});
    if (sensor != nullptr) {
      t.windows.clear();
      for (const sensors::ExposureWindow& w : sensor->ExposureWindows()) {
        t.windows.push_back({w.begin_s, w.end_s});
      }
    }
    timings.push_back(t);
  }
  return timings;
}

// Versions of the layouts of timeline.json (in every entry: the file is an array) and events.json.
constexpr int kTimelineVersion = 1;
constexpr int kEventsVersion = 1;

nlohmann::json TimelineJson(const std::vector<sim::TimelineFrame>& frames,
                            const std::vector<sim::SensorTiming>& timings) {
  nlohmann::json out = nlohmann::json::array();
  for (std::size_t f = 0; f < frames.size(); ++f) {
    nlohmann::json frame;
    frame["version"] = kTimelineVersion;
    frame["frame"] = f;
    frame["time_s"] = frames[f].time_s;
    nlohmann::json exposures = nlohmann::json::array();
    for (const sim::Exposure& e : frames[f].exposures) {
      nlohmann::json windows = nlohmann::json::array();
      for (const sim::TimeWindow& w : e.windows) windows.push_back({w.begin_s, w.end_s});
      exposures.push_back({{"sensor", timings[e.sensor].name},
                           {"index", e.index},
                           {"start_s", e.start_s},
                           {"windows_s", windows}});
    }
    frame["exposures"] = exposures;
    out.push_back(frame);
  }
  return out;
}

// Seconds each person spends inside the vehicle's danger zone (eval/dataset/labels.h), summed over
// the recorded steps.
std::map<int, double> DangerZoneTimes(const ScenarioSession& session, const sim::PoseTrack& track,
                                      double duration_s) {
  std::map<int, double> seconds;
  const scenes::World& world = session.world();
  if (world.vehicle_actor < 0 || track.size() == 0) return seconds;
  constexpr std::size_t kEvery = 5;  // steps between checks
  for (std::size_t i = 0; i < track.size(); i += kEvery) {
    const double t = track.time_s(i);
    if (t >= duration_s) break;
    const std::size_t next = std::min(i + kEvery, track.size() - 1);
    const double dt = track.time_s(next) - t;
    const scenes::WorldPose pose = track.Step(i);
    // The zone at the simulated speed over the next checks' interval.
    const double speed =
        dt > 0 ? (track.Step(next).X_WV.translation() - pose.X_WV.translation()).norm() / dt : 0.0;
    const DangerZone zone = ComputeDangerZone(session.scenario(), world, pose, speed);
    for (std::size_t a = 0; a < world.actors.size(); ++a) {
      if (world.actors[a].kind != scenes::ActorKind::kPerson) continue;
      const core::Vec3 c_W = PersonBoxCentre(world.actors[a], pose.X_WP[a], pose.X_WA[a]);
      if (zone.Contains(pose.X_WV.inverse() * c_W)) seconds[static_cast<int>(a)] += dt;
    }
  }
  return seconds;
}

// The vehicle's outcome: the speed at the first contact (0 without), the closest any person
// came, and how far from the nearest person it stopped (null when it did not stop).
void AddVehicleOutcome(const sim::Simulator& sim, double duration_s, nlohmann::json* v) {
  double impact = 0, min_distance = std::numeric_limits<double>::infinity();
  double stop_margin = std::numeric_limits<double>::infinity();
  for (const sim::CollisionEvent& e : sim.collisions()) {
    if (e.time_s < duration_s) {
      impact = e.vehicle_speed_mps;
      break;
    }
  }
  for (const sim::PersonProximity& p : sim.proximity()) {
    min_distance = std::min(min_distance, p.min_distance_m);
    stop_margin = std::min(stop_margin, p.distance_at_stop_m);
  }
  const sim::BrakingRecord& b = sim.braking();
  const bool stopped = b.stopped() && b.stop_s < duration_s;
  (*v)["impact_speed_mps"] = impact;
  (*v)["min_distance_m"] =
      std::isfinite(min_distance) ? nlohmann::json(min_distance) : nlohmann::json();
  (*v)["stop_margin_m"] =
      stopped && std::isfinite(stop_margin) ? nlohmann::json(stop_margin) : nlohmann::json();
}

// The SHA-256 of the scenario file's bytes (as a dataset manifest's scenario.sha256); null for a
// scenario that did not come from a readable file.
nlohmann::json ScenarioFileSha256(const core::Scenario& scenario) {
  std::error_code ec;
  if (!fs::is_regular_file(scenario.source, ec)) return nullptr;
  return io::Sha256File(scenario.source);
}

nlohmann::json EventsJson(const ScenarioSession& session, const sim::Simulator& sim,
                          double duration_s, const nlohmann::json& scenario_sha256) {
  const core::Scenario& s = session.scenario();
  nlohmann::json out;
  out["format"] = "tofir-events";
  out["version"] = kEventsVersion;
  out["tofir_version"] = core::Version();
  out["scenario_sha256"] = scenario_sha256;
  out["scenario"] = s.name;
  out["seed"] = s.seed;
  out["duration_s"] = duration_s;
  out["timestep_s"] = sim.timestep_s();
  out["steps"] = sim.steps();
  nlohmann::json collisions = nlohmann::json::array();
  for (const sim::CollisionEvent& e : sim.collisions()) {
    if (e.time_s >= duration_s) continue;
    collisions.push_back({{"time_s", e.time_s},
                          {"person", e.person},
                          {"instance_id", session.world().actors[e.actor].instance_id},
                          {"vehicle_speed_mps", e.vehicle_speed_mps},
                          {"position_m", Vec(e.position_m)}});
  }
  out["collisions"] = collisions;
  const std::map<int, double> danger = DangerZoneTimes(session, sim.track(), duration_s);
  nlohmann::json people = nlohmann::json::array();
  for (const sim::PersonProximity& p : sim.proximity()) {
    const auto it = danger.find(p.actor);
    people.push_back(
        {{"name", p.person},
         {"min_distance_m", std::isfinite(p.min_distance_m) ? nlohmann::json(p.min_distance_m)
                                                            : nlohmann::json(nullptr)},
         {"time_of_min_s", p.time_of_min_s},
         {"danger_zone_s", it == danger.end() ? 0.0 : it->second}});
  }
  out["people"] = people;
  if (s.vehicle) {
    nlohmann::json v;
    v["brake_alert_s"] =
        s.vehicle->brake_alert_s ? nlohmann::json(*s.vehicle->brake_alert_s) : nlohmann::json();
    v["reaction_s"] = s.vehicle->reaction_s;
    // Braking and stop, null where they did not happen before duration_s.
    const sim::BrakingRecord& b = sim.braking();
    const bool braked = b.braking() && b.brake_start_s < duration_s;
    const bool stopped = braked && b.stopped() && b.stop_s < duration_s;
    v["brake_start_s"] = braked ? nlohmann::json(b.brake_start_s) : nlohmann::json();
    v["speed_at_brake_mps"] = braked ? nlohmann::json(b.speed_at_brake_mps) : nlohmann::json();
    v["stop_s"] = stopped ? nlohmann::json(b.stop_s) : nlohmann::json();
    v["stopping_distance_m"] = stopped ? nlohmann::json(b.stopping_distance_m) : nlohmann::json();
    const sim::VehicleState state = sim.vehicle_state();
    v["final_speed_mps"] = state.speed_mps;
    v["distance_m"] = state.distance_m;
    AddVehicleOutcome(sim, duration_s, &v);
    out["vehicle"] = v;
  }
  return out;
}

// One MP4 per view in MPEG-4 part 2 (mp4v: FFmpeg's own encoder, whose output is the same on
// every run; x264's frame threads made H.264 output vary between runs here), else H.264. It is
// written to "<name>.tmp<suffix>.mp4" (OpenCV picks the container from the extension) and
// renamed into place by Finish(); an unfinished one is removed.
class Video {
 public:
  Video(const std::string& path, double fps, int width, int height)
      : path_(path), temp_(TempName(path)) {
    for (const char* codec : {"mp4v", "avc1"}) {
      writer_.open(temp_, cv::VideoWriter::fourcc(codec[0], codec[1], codec[2], codec[3]), fps,
                   cv::Size(width, height));
      if (writer_.isOpened()) {
        codec_ = codec;
        return;
      }
    }
    Remove();
    throw core::Error(core::Location{path, 0, 0},
                      "OpenCV's VideoWriter cannot write MP4 here (neither avc1 nor mp4v)");
  }
  ~Video() {
    if (!finished_) Remove();
  }
  Video(const Video&) = delete;
  Video& operator=(const Video&) = delete;
  void Write(const core::ImageU8& rgb) {
    cv::Mat m(rgb.height(), rgb.width(), CV_8UC3, const_cast<uint8_t*>(rgb.data())), bgr;
    cv::cvtColor(m, bgr, cv::COLOR_RGB2BGR);
    writer_.write(bgr);
  }
  void Finish() {
    writer_.release();
    io::CommitFile(temp_, path_);
    finished_ = true;
  }
  const std::string& codec() const { return codec_; }

 private:
  static std::string TempName(const std::string& path) {
    const fs::path p(path);
    return (p.parent_path() /
            (p.stem().string() + ".tmp" + io::UniqueNameSuffix() + p.extension().string()))
        .string();
  }
  void Remove() {
    writer_.release();
    std::error_code ec;
    fs::remove(temp_, ec);
  }

  std::string path_, temp_;
  cv::VideoWriter writer_;
  std::string codec_;
  bool finished_ = false;
};

// What a run writes at the top of its folder (report.html: `tofir run --report`).
bool IsRunOutput(const std::string& name) {
  return name == "frames" || name == "previews" || name == "timeline.json" ||
         name == "events.json" || name == "report.html" || name == "loop_timing.json";
}

// A temporary file or staging folder a killed run left: "<name>.tmp<suffix>[.ext]" or
// "<name>.partial<suffix>".
bool IsLeftover(const std::string& name) {
  return name.find(".tmp") != std::string::npos || name.find(".partial") != std::string::npos;
}

// Readies out_dir for a run (see RunOptions::force).
void PrepareOutDir(const fs::path& out, bool force) {
  const core::Location where{out.string(), 0, 0};
  std::error_code ec;
  if (fs::exists(out, ec)) {
    if (!fs::is_directory(out, ec)) throw core::Error(where, "--out exists and is not a folder");
    // A previous run: timeline.json or events.json, or nothing but run outputs, leftovers and
    // `tofir demo`'s world.glb (an older out/demo).
    bool previous_run =
        fs::exists(out / "timeline.json", ec) || fs::exists(out / "events.json", ec);
    bool empty = true, only_outputs = true;
    for (const fs::directory_entry& e : fs::directory_iterator(out, ec)) {
      const std::string name = e.path().filename().string();
      empty = false;
      if (!IsRunOutput(name) && !IsLeftover(name) && name != "world.glb") only_outputs = false;
    }
    previous_run = previous_run || (!empty && only_outputs);
    if (!empty && !previous_run && !force) {
      throw core::Error(where,
                        "--out is a non-empty folder that is not a previous `tofir run` (no "
                        "timeline.json or events.json, and other files than a run's): pass "
                        "--force to clear it");
    }
    if (!empty && force) {
      // Never clear the root or a folder holding the working directory.
      const fs::path canon = fs::weakly_canonical(out, ec);
      const std::string c = canon.string() + "/";
      const std::string w = fs::weakly_canonical(fs::current_path(ec), ec).string() + "/";
      if (canon == canon.root_path() || w.compare(0, c.size(), c) == 0) {
        throw core::Error(where, "--force will not clear the root or the working directory");
      }
      previous_run = false;
    }
    // A previous run loses its outputs and leftovers; with --force everything goes.
    std::vector<fs::path> doomed;
    for (const fs::directory_entry& e : fs::directory_iterator(out, ec)) {
      const std::string name = e.path().filename().string();
      if (!previous_run || IsRunOutput(name) || IsLeftover(name)) doomed.push_back(e.path());
    }
    for (const fs::path& p : doomed) {
      fs::remove_all(p, ec);
      if (ec) throw core::Error(core::Location{p.string(), 0, 0}, "cannot remove: " + ec.message());
    }
  }
  fs::create_directories(out, ec);
  if (ec) throw core::Error(where, "cannot create folder: " + ec.message());
}

}  // namespace

nlohmann::json RunSummary::ToJson() const {
  return {{"frames", frames},
          {"sim_steps", sim_steps},
          {"sim_wall_s", sim_wall_s},
          {"render_wall_s", render_wall_s},
          {"preview_wall_s", preview_wall_s},
          {"total_wall_s", total_wall_s},
          {"sim_share", total_wall_s > 0 ? sim_wall_s / total_wall_s : 0.0},
          {"sim_steps_per_s", sim_wall_s > 0 ? sim_steps / sim_wall_s : 0.0},
          {"collisions", collisions},
          {"pipeline", pipeline},
          {"loop_timing", loop_timing},
          {"video_codec", video_codec}};
}

namespace {

// Simulates up to time t; the wall time counts as simulation time.
void AdvanceSimulation(double t, sim::Simulator* simulator, RunSummary* summary) {
  const Clock::time_point t0 = Clock::now();
  simulator->AdvanceTo(t);
  summary->sim_wall_s += core::SecondsSince(t0);
}

// The simulation from where it is to `duration`, a simulated second at a time with a progress
// line (the same steps as one AdvanceTo: the step is fixed).
void FinishSimulation(double duration, const RunOptions& options, sim::Simulator* simulator,
                      RunSummary* summary) {
  const double from = simulator->track().end_s();
  const auto seconds = static_cast<int64_t>(std::ceil(duration - from));
  core::Progress progress("simulate", std::max<int64_t>(seconds, 1), "simulated s",
                          options.progress && seconds > 1 ? stderr : nullptr);
  for (int64_t k = 1; k < seconds; ++k) {
    AdvanceSimulation(from + static_cast<double>(k), simulator, summary);
    progress.Advance();
  }
  AdvanceSimulation(duration, simulator, summary);
  progress.Advance();
}

// "a run of 86400 s (...)": how the budget errors of a run begin.
std::string RunText(double duration) {
  return "a run of " + core::FormatNumber(duration) +
         " s (--duration, else the scenario's duration_s)";
}

// The pose track of a run of `duration` (every part at every simulation step) within
// core::kMaxPoseTrackBytes; core::Error naming the longest duration that fits otherwise.
void CheckPoseTrackBudget(const core::Location& where, const sim::Simulator& simulator,
                          double duration) {
  const double step_bytes = static_cast<double>(simulator.track().bytes_per_step());
  const double steps_per_s = 1.0 / simulator.timestep_s();
  const double bytes = (duration * steps_per_s + 2) * step_bytes;
  const auto limit = static_cast<double>(core::kMaxPoseTrackBytes);
  if (bytes <= limit) return;
  const double longest = std::floor(limit / step_bytes / steps_per_s - 1);
  throw core::Error(where, RunText(duration) + " records " + core::BytesText(bytes) +
                               " of poses (" + std::to_string(simulator.track().poses_per_step()) +
                               " per simulation step), more than the limit of " +
                               core::BytesText(limit) + "; this scenario runs at most " +
                               core::FormatNumber(longest) + " s: lower --duration");
}

// The time line's sensor frames (each sensor's rate times the duration, plus one) within
// core::kMaxRunFrames, and, when they are written, their pixels within core::kMaxOutputPixels.
void CheckFrameBudgets(const core::Location& where, const sensors::Rig& rig,
                       const std::vector<sim::SensorTiming>& timings, double duration,
                       bool sensor_frames) {
  double exposures = 0, pixels = 0;
  for (int i = 0; i < rig.size(); ++i) {
    const double n = std::floor(duration * timings[i].rate_hz) + 1;
    const core::CameraIntrinsics& k = rig.calibration().sensors[i].intrinsics;
    exposures += n;
    pixels += n * k.width * k.height;
  }
  if (exposures > static_cast<double>(core::kMaxRunFrames)) {
    throw core::Error(where, RunText(duration) + " makes up to " + core::FormatNumber(exposures) +
                                 " sensor frames, more than the limit of " +
                                 std::to_string(core::kMaxRunFrames) +
                                 ": lower --duration or --rate");
  }
  if (sensor_frames && pixels > static_cast<double>(core::kMaxOutputPixels)) {
    throw core::Error(where, RunText(duration) + " writes " + core::FormatNumber(pixels) +
                                 " sensor pixels, more than the limit of " +
                                 std::to_string(core::kMaxOutputPixels) +
                                 ": lower --duration or --rate");
  }
}

// Sensor frames, each as soon as the simulation has covered its exposures.
void WriteSensorFrames(const std::vector<sim::SensorTiming>& timings,
                       const std::vector<sim::TimelineFrame>& frames, const fs::path& out,
                       const RunOptions& options, ScenarioSession* session,
                       sim::Simulator* simulator, LoopDriver* loop, RunSummary* summary) {
  core::Progress progress("run " + session->scenario().name, static_cast<int64_t>(frames.size()),
                          "frames", options.progress ? stderr : nullptr);
  for (std::size_t f = 0; f < frames.size(); ++f) {
    AdvanceSimulation(frames[f].end_s(), simulator, summary);
    std::vector<std::string> names;
    for (const sim::Exposure& e : frames[f].exposures) names.push_back(timings[e.sensor].name);
    session->SelectSensors(names);
    const Clock::time_point t0 = Clock::now();
    const std::string dir = (out / "frames" / FrameName(static_cast<int64_t>(f))).string();
    std::vector<sensors::GroundTruthImages> ground_truth;
    session->WriteFrame(frames[f].time_s, static_cast<int>(f), dir, options.threads,
                        loop ? &ground_truth : nullptr);
    summary->render_wall_s += core::SecondsSince(t0);
    // The closed loop sees the frame and may alert the vehicle before the simulation goes on.
    if (loop) loop->Step(frames[f].time_s, dir, ground_truth);
    progress.Advance();
  }
  summary->frames = static_cast<int>(frames.size());
}

// The preview marks at time t: the vehicle path so far (a point every path_every steps, from
// *next_step on) and the collisions until t.
void UpdatePreviewMarks(const sim::Simulator& simulator, double t, std::size_t path_every,
                        std::size_t* next_step, sim::PreviewMarks* marks) {
  const sim::PoseTrack& track = simulator.track();
  for (; *next_step < track.size() && track.time_s(*next_step) <= t; *next_step += path_every) {
    marks->vehicle_path_m.push_back(track.Step(*next_step).X_WV.translation());
  }
  marks->collisions_m.clear();
  marks->hit_actors.clear();
  for (const sim::CollisionEvent& e : simulator.collisions()) {
    if (e.time_s > t) continue;
    marks->collisions_m.push_back(e.position_m);
    marks->hit_actors.push_back(e.actor);
  }
}

// Previews from the track: a PNG per view and preview frame, and an MP4 per view.
void WritePreviews(const ScenarioSession& session, const sim::Simulator& simulator, double duration,
                   const fs::path& out, const RunOptions& options, RunSummary* summary) {
  const Clock::time_point t0 = Clock::now();
  sim::PreviewRenderer previews(simulator.model(), session.world(), options.preview_width,
                                options.preview_height);
  std::vector<std::unique_ptr<Video>> videos;
  for (sim::PreviewView view : previews.views()) {
    fs::create_directories(out / "previews" / sim::PreviewViewName(view));
    videos.push_back(std::make_unique<Video>(
        (out / "previews" / (std::string(sim::PreviewViewName(view)) + ".mp4")).string(),
        options.preview_fps, options.preview_width, options.preview_height));
    summary->video_codec = videos.back()->codec();
  }
  core::Progress progress("previews",
                          static_cast<int64_t>(std::ceil(duration * options.preview_fps)), "frames",
                          options.progress ? stderr : nullptr);
  sim::PreviewMarks marks;
  std::size_t next_step = 0;
  const std::size_t path_every =
      std::max<std::size_t>(1, static_cast<std::size_t>(0.1 / simulator.timestep_s()));
  for (int64_t k = 0;; ++k) {
    const double t = static_cast<double>(k) / options.preview_fps;
    if (t >= duration) break;
    UpdatePreviewMarks(simulator, t, path_every, &next_step, &marks);
    const scenes::WorldPose pose = simulator.track().PoseAt(t);
    const std::vector<sim::PreviewView> views = previews.views();
    for (std::size_t v = 0; v < views.size(); ++v) {
      const core::ImageU8 image = previews.Render(pose, marks, views[v]);
      io::WritePng8(
          (out / "previews" / sim::PreviewViewName(views[v]) / (FrameName(k) + ".png")).string(),
          image);
      videos[v]->Write(image);
    }
    progress.Advance();
  }
  for (const std::unique_ptr<Video>& video : videos) video->Finish();
  summary->preview_wall_s = core::SecondsSince(t0);
}

}  // namespace

RunSummary RunScenario(const core::Scenario& scenario, const RunOptions& options) {
  const Clock::time_point start = Clock::now();
  RunSummary summary;
  const double duration = options.duration_s > 0 ? options.duration_s : scenario.duration_s;
  const fs::path out(options.out_dir);
  const nlohmann::json scenario_sha256 = ScenarioFileSha256(scenario);

  // World, rig and sensors; the MuJoCo model (its build counts as simulation time), whose track
  // the sensors render from. Each sensor's state (the thermal bolometer lag and AGC smoothing)
  // carries from frame to frame.
  ScenarioSession session(scenario, options.quality);
  const Clock::time_point build_start = Clock::now();
  sim::Simulator simulator(session.world(), session.scenario());
  summary.sim_wall_s += core::SecondsSince(build_start);
  session.SetPoseSource(simulator.MakePoseSource());
  session.CarrySensorState(true);
  // The closed loop, when a detector drives the vehicle.
  loop::LoopConfig loop_config = loop::ReadLoopConfig(scenario);
  if (!options.detector.empty()) loop_config.pipeline = options.detector;
  if (!options.response.empty()) loop_config.response = options.response;
  std::unique_ptr<LoopDriver> loop;
  if (loop_config.pipeline != "none") {
    if (!options.sensor_frames) {
      throw core::Error(
          "the closed loop needs the sensor frames: drop --no-frames or use "
          "--detector none");
    }
    loop = std::make_unique<LoopDriver>(session, loop_config, &simulator);
  }
  summary.pipeline = loop_config.pipeline;

  // The time line of every sensor's exposures, once the run is known to fit its budgets.
  const std::vector<sim::SensorTiming> timings = SensorTimings(session.rig(), options.rate_hz);
  const core::Location where{scenario.source, 0, 0};
  CheckPoseTrackBudget(where, simulator, duration);
  CheckFrameBudgets(where, session.rig(), timings, duration, options.sensor_frames);
  // The output folder, cleared of an earlier run's outputs.
  PrepareOutDir(out, options.force);
  const std::vector<sim::TimelineFrame> frames = sim::MakeTimeline(timings, duration);
  io::WriteFileAtomic((out / "timeline.json").string(),
                      TimelineJson(frames, timings).dump(2) + "\n");

  // Sensor frames as the simulation goes, then the simulation to its end.
  if (options.sensor_frames) {
    WriteSensorFrames(timings, frames, out, options, &session, &simulator, loop.get(), &summary);
  }
  FinishSimulation(duration, options, &simulator, &summary);

  // Previews of the whole track.
  if (options.previews) WritePreviews(session, simulator, duration, out, options, &summary);

  // Events and the summary.
  nlohmann::json events = EventsJson(session, simulator, duration, scenario_sha256);
  if (loop) {
    events["closed_loop"] = loop->EventsJson();
    summary.loop_timing = loop->TimingJson();
    io::WriteFileAtomic((out / "loop_timing.json").string(), summary.loop_timing.dump(2) + "\n");
  }
  io::WriteFileAtomic((out / "events.json").string(), events.dump(2) + "\n");
  summary.sim_steps = simulator.steps();
  for (const sim::CollisionEvent& e : simulator.collisions()) {
    if (e.time_s < duration) ++summary.collisions;
  }
  summary.total_wall_s = core::SecondsSince(start);
  return summary;
}

}  // namespace tofir::eval
