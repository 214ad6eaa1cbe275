// `detector.ego_motion: icp` in the closed loop (docs/closed_loop.md "Ego-motion"): the LHD
// drives 2 m/s past crates on both sides of its path, its SR4000 low (1 m) and pitched 10° down
// so that its rays meet the floor within the 5 m unambiguous range (the points ICP may use).
// Every ToF frame after the first is matched, events.json reports the drift of both sources,
// and 1 and 2 threads give the same outputs.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/scenario.h"
#include "eval/run/scenario_run.h"
#include "loop/closed_loop.h"
#include "loop/loop_config.h"
#include "tests/test_util.h"

namespace tofir::eval {
namespace {

namespace fs = std::filesystem;

// Crates 1.6 m long and 0.8 m high: too long and too low for the depth clusters' person rule,
// so nothing is masked as a person; the floor alone would constrain no planar direction.
const char* kCrates =
    "name: icp_crates\n"
    "seed: 5\n"
    "duration_s: 3\n"
    "world:\n"
    "  type: primitives\n"
    "  air_temperature_c: 25\n"
    "  objects:\n"
    "    - {name: floor, shape: plane, size_m: [60, 20, 0], pose_m: [25, 0, 0], "
    "temperature_c: 25}\n"
    "    - {name: crate_l1, shape: box, size_m: [1.6, 0.6, 0.8], pose_m: [7, 1.6, 0.4]}\n"
    "    - {name: crate_r1, shape: box, size_m: [1.6, 0.6, 0.8], pose_m: [9, -1.6, 0.4]}\n"
    "    - {name: crate_l2, shape: box, size_m: [1.6, 0.6, 0.8], pose_m: [11, 1.6, 0.4]}\n"
    "    - {name: crate_r2, shape: box, size_m: [1.6, 0.6, 0.8], pose_m: [13, -1.6, 0.4]}\n"
    "    - {name: crate_l3, shape: box, size_m: [1.6, 0.6, 0.8], pose_m: [15, 1.6, 0.4]}\n"
    "    - {name: crate_r3, shape: box, size_m: [1.6, 0.6, 0.8], pose_m: [17, -1.6, 0.4]}\n"
    "vehicle: {type: lhd, start_m: [0, 0, 0], speed_mps: 2.0, brake_decel_mps2: 3.0, "
    "reaction_s: 1.0}\n"
    "rig:\n"
    "  mount: vehicle\n"
    "  pose_m: [4.1, 0, 1.0]\n"
    "  rpy_deg: [0, 10, 0]\n"
    "  sensors:\n"
    "    - {name: tof, model: sr4000}\n"
    "detector:\n"
    "  latency_s: 0.1\n"
    "  ego_motion: icp\n";

nlohmann::json ReadJson(const fs::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

TEST(IcpLoop, SettingsErrorsNameTheKey) {
  const std::string base = kCrates;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"  ego_motion: lidar\n", "crates.yaml:24:15: detector.ego_motion must be one of"},
      {"  icp: {voxel_m: 0}\n", "crates.yaml:24:18: detector.icp.voxel_m must be in [0.01, 1]"},
  };
  const std::string without_key = base.substr(0, base.rfind("  ego_motion: icp\n"));
  for (const auto& [line, message] : cases) {
    try {
      loop::ReadLoopConfig(core::LoadScenarioString(without_key + line, "crates.yaml"));
      ADD_FAILURE() << "accepted " << line;
    } catch (const core::Error& e) {
      EXPECT_EQ(std::string(e.what()).rfind(message, 0), 0u) << e.what();
    }
  }
  EXPECT_EQ(loop::ReadLoopConfig(core::LoadScenarioString(base, "crates.yaml")).ego_motion, "icp");
}

TEST(IcpLoop, NeedsADepthSensor) {
  loop::LoopConfig config;
  config.ego_motion = "icp";
  core::RigCalibration rig;
  rig.sensors.push_back({"thermal", "flir_a300", {}, core::Transform::Identity(), 30, 0});
  try {
    loop::ClosedLoop loop(config, rig, {"thermal"}, loop::VehicleKnowledge{}, nullptr);
    ADD_FAILURE() << "accepted a rig without a depth sensor";
  } catch (const core::Error& e) {
    EXPECT_STREQ(e.what(), "detector.ego_motion icp needs a ToF camera or a Kinect on the rig");
  }
}

TEST(IcpLoop, MatchesEveryToFFrameTheSameForAnyThreadCount) {
  const core::Scenario scenario = core::LoadScenarioString(kCrates, "crates.yaml");
  std::vector<fs::path> dirs;
  for (int threads : {1, 2}) {
    RunOptions options;
    options.out_dir = testing::TempDir("icp_loop_threads" + std::to_string(threads)).string();
    options.rate_hz = 5;
    options.previews = false;
    options.progress = false;
    options.threads = threads;
    options.detector = "depth";
    RunScenario(scenario, options);
    dirs.push_back(options.out_dir);
  }
  const nlohmann::json events = ReadJson(dirs[0] / "events.json");
  EXPECT_EQ(events, ReadJson(dirs[1] / "events.json"));
  int frames = 0;
  for (const auto& entry : fs::directory_iterator(dirs[0] / "frames")) {
    const fs::path rel = fs::relative(entry.path(), dirs[0]) / "detections.json";
    EXPECT_EQ(ReadJson(dirs[0] / rel), ReadJson(dirs[1] / rel)) << rel;
    ++frames;
  }
  ASSERT_EQ(frames, 15);  // 3 s at 5 Hz

  const nlohmann::json& ego = events["closed_loop"]["ego_motion"];
  EXPECT_EQ(ego["loop_uses"], "icp");
  EXPECT_EQ(ego["source"], "odometry");
  const nlohmann::json& icp = ego["icp"];
  ASSERT_TRUE(icp.is_object()) << ego.dump(2);
  EXPECT_EQ(icp["source"], "icp");
  EXPECT_EQ(icp["matched_frames"].get<int>(), frames - 1);
  EXPECT_LT(icp["failed_frames"].get<int>(), icp["matched_frames"].get<int>());
  // Both drove the same 5.6 m of truth. The odometry reads 1 % fast (0.056 m along the path);
  // ICP keeps the odometry's increment along every direction the crates do not pin and moves
  // it by at most max_correction_m per frame elsewhere, so it ends near the odometry's error:
  // within twice it is a loose bound that still catches a chain that ran off.
  EXPECT_EQ(icp["distance_m"], ego["distance_m"]);
  EXPECT_LT(icp["position_error_m"].get<double>(), 2 * ego["position_error_m"].get<double>());
  EXPECT_TRUE(icp["drift_per_10m_m"].is_number());
}

}  // namespace
}  // namespace tofir::eval
