// `tofir run` end to end on small analytic scenes: the ToF renders each bucket from its own
// simulated pose, and a run is byte-identical for any thread count, with non-blank previews.
#include "eval/run/scenario_run.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "eval/run/scenario_session.h"
#include "sim/simulator.h"
#include "tests/test_util.h"

namespace tofir::eval {
namespace {

namespace fs = std::filesystem;

// A person crossing 3 m in front of a ToF camera, a wall behind; the vehicle parked aside.
const char* kCrossing =
    "name: crossing\n"
    "seed: 7\n"
    "world:\n"
    "  type: primitives\n"
    "  objects:\n"
    "    - {name: wall, shape: box, size_m: [0.1, 12, 4], pose_m: [6, 0, 2]}\n"
    "people:\n"
    "  - {name: walker, start_m: [3, -1.5, 0], waypoints_m: [[3, 1.5, 0]], speed_mps: 1.4}\n"
    "vehicle: {type: lhd, start_m: [-6, 0, 0], speed_mps: 1.0}\n"
    "rig:\n"
    "  mount: vehicle\n"
    "  pose_m: [4.1, 0, 1.2]\n"
    "  sensors:\n"
    "    - {name: tof, model: sr4000}\n";

// Records every time a sensor asks for.
class RecordingSource : public scenes::PoseSource {
 public:
  RecordingSource(std::unique_ptr<scenes::PoseSource> inner, std::vector<double>* times)
      : inner_(std::move(inner)), times_(times) {}
  scenes::WorldPose PoseAt(double t) const override {
    times_->push_back(t);
    return inner_->PoseAt(t);
  }

 private:
  std::unique_ptr<scenes::PoseSource> inner_;
  std::vector<double>* times_;
};

TEST(ScenarioRun, ToFFrameUsesOneSimulatedPosePerBucket) {
  ScenarioSession session(core::LoadScenarioString(kCrossing, "crossing.yaml"));
  sim::Simulator simulator(session.world(), session.scenario());
  std::vector<double> times;
  session.SetPoseSource(std::make_unique<RecordingSource>(simulator.MakePoseSource(), &times));
  const double t0 = 1.0;
  simulator.AdvanceTo(t0 + 0.05);
  session.WriteFrame(t0, 0, (testing::TempDir("run_buckets") / "f").string(), 2);
  // SR4000 preset: 3 ms integration + 1 ms readout per bucket.
  std::set<long> starts_us;
  for (double t : times) starts_us.insert(std::lround((t - t0) * 1e6));
  for (long k = 0; k < 4; ++k) EXPECT_TRUE(starts_us.count(4000 * k)) << "bucket " << k;
  // Four different poses of the walker, one per bucket start (1.4 m/s x 4 ms = 5.6 mm apart).
  std::vector<core::Vec3> at;
  for (int k = 0; k < 4; ++k) {
    at.push_back(simulator.track().PoseAt(t0 + 0.004 * k).X_WA[0].translation());
  }
  for (int k = 1; k < 4; ++k) EXPECT_NEAR((at[k] - at[k - 1]).norm(), 1.4 * 0.004, 1e-4);
}

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(ScenarioRun, IdenticalForAnyThreadCountWithPreviews) {
  const core::Scenario scenario = core::LoadScenarioString(kCrossing, "crossing.yaml");
  RunOptions options;
  options.duration_s = 0.3;
  options.rate_hz = 10;
  options.preview_fps = 10;
  options.preview_width = 320;
  options.preview_height = 180;
  options.progress = false;
  std::vector<fs::path> dirs;
  for (int threads : {1, 2}) {
    options.threads = threads;
    options.out_dir = testing::TempDir("run_threads" + std::to_string(threads)).string();
    const RunSummary summary = RunScenario(scenario, options);
    EXPECT_EQ(summary.frames, 3);
    dirs.push_back(options.out_dir);
  }
  int compared = 0;
  for (const auto& entry : fs::recursive_directory_iterator(dirs[0])) {
    if (!entry.is_regular_file()) continue;
    const fs::path rel = fs::relative(entry.path(), dirs[0]);
    ASSERT_TRUE(fs::exists(dirs[1] / rel)) << rel;
    EXPECT_TRUE(ReadFile(entry.path()) == ReadFile(dirs[1] / rel)) << rel << " differs";
    ++compared;
  }
  EXPECT_GT(compared, 20);
  for (const char* view : {"chase", "top", "rig"}) {
    const cv::Mat image = cv::imread((dirs[0] / "previews" / view / "000002.png").string());
    ASSERT_FALSE(image.empty()) << view;
    cv::Scalar mean, stddev;
    cv::meanStdDev(image, mean, stddev);
    EXPECT_GT(stddev[0] + stddev[1] + stddev[2], 10.0) << view << " preview looks blank";
    EXPECT_TRUE(fs::file_size(dirs[0] / "previews" / (std::string(view) + ".mp4")) > 1000);
  }
  EXPECT_TRUE(fs::exists(dirs[0] / "events.json"));
  EXPECT_TRUE(fs::exists(dirs[0] / "frames" / "000002" / "tof_distance_mm.png"));
}

nlohmann::json ReadJson(const fs::path& p) { return nlohmann::json::parse(ReadFile(p)); }

RunOptions EventsOnly(const fs::path& dir) {
  RunOptions options;
  options.out_dir = dir.string();
  options.duration_s = 4.0;
  options.sensor_frames = false;
  options.previews = false;
  options.progress = false;
  return options;
}

// events.json reports the vehicle's braking and stop: brakes on at alert + reaction, stopped
// v / a later after v^2 / (2 a) (3 m/s, 3 m/s^2: 1 s and 1.5 m).
TEST(ScenarioRun, EventsReportBrakingAndStop) {
  std::string text = kCrossing;
  const std::string from = "speed_mps: 1.0}";
  text.replace(text.find(from), from.size(),
               "speed_mps: 3.0, reaction_s: 0.5, brake_decel_mps2: 3, brake_alert_s: 0.5}");
  const fs::path dir = testing::TempDir("run_events");
  RunScenario(core::LoadScenarioString(text, "crossing.yaml"), EventsOnly(dir));
  const nlohmann::json v = ReadJson(dir / "events.json").at("vehicle");
  EXPECT_DOUBLE_EQ(v.at("brake_alert_s").get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(v.at("reaction_s").get<double>(), 0.5);
  EXPECT_NEAR(v.at("brake_start_s").get<double>(), 1.0, 0.0021);
  EXPECT_NEAR(v.at("speed_at_brake_mps").get<double>(), 3.0, 0.03);
  EXPECT_NEAR(v.at("stop_s").get<double>() - v.at("brake_start_s").get<double>(), 1.0, 0.05);
  EXPECT_NEAR(v.at("stopping_distance_m").get<double>(), 1.5, 0.05 * 1.5);
  EXPECT_NEAR(v.at("final_speed_mps").get<double>(), 0.0, 1e-3);

  // Without an alert: no braking, no stop.
  const fs::path dir2 = testing::TempDir("run_events_none");
  RunScenario(core::LoadScenarioString(kCrossing, "crossing.yaml"), EventsOnly(dir2));
  const nlohmann::json v2 = ReadJson(dir2 / "events.json").at("vehicle");
  EXPECT_TRUE(v2.at("brake_alert_s").is_null());
  EXPECT_TRUE(v2.at("brake_start_s").is_null());
  EXPECT_TRUE(v2.at("stop_s").is_null());
  EXPECT_TRUE(v2.at("stopping_distance_m").is_null());
}

// The danger zone follows the simulated speed: a person standing ahead is inside it while the
// vehicle approaches, and outside once it has braked to a stop 1.7 m short (the zone then ends
// 1 m ahead of the front). At the configured 2 m/s the zone would keep them in it to the end.
TEST(ScenarioRun, DangerZoneShrinksAsTheVehicleStops) {
  std::string text = kCrossing;
  const std::string walker =
      "{name: walker, start_m: [3, -1.5, 0], waypoints_m: [[3, 1.5, 0]], "
      "speed_mps: 1.4}";
  text.replace(text.find(walker), walker.size(), "{name: walker, start_m: [2.5, 0, 0]}");
  const std::string from = "speed_mps: 1.0}";
  text.replace(text.find(from), from.size(),
               "speed_mps: 2.0, reaction_s: 0.5, brake_decel_mps2: 3, brake_alert_s: 0.5}");
  text = "duration_s: 4\n" + text;
  const fs::path dir = testing::TempDir("run_danger");
  RunScenario(core::LoadScenarioString(text, "danger.yaml"), EventsOnly(dir));
  const nlohmann::json events = ReadJson(dir / "events.json");
  EXPECT_TRUE(events.at("collisions").empty());
  const double inside = events.at("people").at(0).at("danger_zone_s").get<double>();
  EXPECT_GT(inside, 0.2);
  EXPECT_LT(inside, 1.5);
}

// Reversing, the danger zone lies behind the rear: a person standing 3 m behind it is in the
// zone as the vehicle backs towards them (2 m/s, zone 2 + 4 / 6 + 1 = 3.7 m deep, 1.45 m to
// each side), one as far ahead of its front never is.
TEST(ScenarioRun, ReversingDangerZoneIsBehindTheRear) {
  const std::string text =
      "name: reversing\n"
      "duration_s: 1\n"
      "world: {type: primitives, objects: [{shape: box, size_m: [1, 1, 1], pose_m: [0, 9, 0.5]}]}\n"
      "people:\n"
      "  - {name: behind, start_m: [-4.8, 0, 0]}\n"
      "  - {name: ahead, start_m: [7.1, 0, 0]}\n"
      "vehicle: {type: lhd, start_m: [0, 0, 0], direction: reverse, speed_mps: 2.0}\n"
      "rig: {mount: world, sensors: [{name: tof, model: sr4000}]}\n";
  const fs::path dir = testing::TempDir("run_reverse_zone");
  RunOptions options = EventsOnly(dir);
  options.duration_s = 1.0;
  RunScenario(core::LoadScenarioString(text, "reversing.yaml"), options);
  const nlohmann::json events = ReadJson(dir / "events.json");
  EXPECT_TRUE(events.at("collisions").empty());
  EXPECT_GT(events.at("people").at(0).at("danger_zone_s").get<double>(), 0.9);
  EXPECT_EQ(events.at("people").at(1).at("danger_zone_s").get<double>(), 0.0);
}

// A previous run's folder is replaced (outputs and leftovers gone); any other non-empty folder
// is refused unless force, which clears it.
TEST(ScenarioRun, OutputFolderIsReplacedRefusedOrForced) {
  const core::Scenario scenario = core::LoadScenarioString(kCrossing, "crossing.yaml");
  const fs::path dir = testing::TempDir("run_out");
  RunOptions options = EventsOnly(dir);
  options.duration_s = 0.2;
  RunScenario(scenario, options);
  ASSERT_TRUE(fs::exists(dir / "events.json"));
  // What a killed run leaves, and an old preview.
  fs::create_directories(dir / "frames" / "000000.partial123");
  fs::create_directories(dir / "previews" / "top");
  std::ofstream(dir / "previews" / "top.mp4") << "old";
  std::ofstream(dir / "events.json.tmp99") << "half";
  std::ofstream(dir / "notes.txt") << "mine";
  RunScenario(scenario, options);
  EXPECT_FALSE(fs::exists(dir / "frames"));
  EXPECT_FALSE(fs::exists(dir / "previews"));
  EXPECT_FALSE(fs::exists(dir / "events.json.tmp99"));
  EXPECT_TRUE(fs::exists(dir / "notes.txt"));  // not the run's: kept
  EXPECT_TRUE(fs::exists(dir / "events.json"));

  const fs::path other = testing::TempDir("run_other");
  std::ofstream(other / "precious.txt") << "data";
  options.out_dir = other.string();
  EXPECT_THROW(RunScenario(scenario, options), core::Error);
  EXPECT_TRUE(fs::exists(other / "precious.txt"));
  EXPECT_FALSE(fs::exists(other / "events.json"));
  // An older `tofir demo` folder (frames/, previews/, world.glb) counts as a previous run.
  const fs::path demo = testing::TempDir("run_demo");
  fs::create_directories(demo / "frames" / "000000");
  std::ofstream(demo / "world.glb") << "glb";
  options.out_dir = demo.string();
  RunScenario(scenario, options);
  EXPECT_FALSE(fs::exists(demo / "frames"));
  EXPECT_TRUE(fs::exists(demo / "events.json"));

  options.out_dir = other.string();
  options.force = true;
  RunScenario(scenario, options);
  EXPECT_FALSE(fs::exists(other / "precious.txt"));
  EXPECT_TRUE(fs::exists(other / "events.json"));
  EXPECT_TRUE(fs::exists(other / "timeline.json"));
}

// The MP4s appear under their final names only, no temporary file left.
TEST(ScenarioRun, PreviewVideosCommittedWithoutTemporaries) {
  const fs::path dir = testing::TempDir("run_videos");
  RunOptions options = EventsOnly(dir);
  options.duration_s = 0.3;
  options.previews = true;
  options.preview_width = 160;
  options.preview_height = 90;
  RunScenario(core::LoadScenarioString(kCrossing, "crossing.yaml"), options);
  for (const char* view : {"chase", "top", "rig"}) {
    EXPECT_TRUE(fs::exists(dir / "previews" / (std::string(view) + ".mp4"))) << view;
  }
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  }
}

}  // namespace
}  // namespace tofir::eval
