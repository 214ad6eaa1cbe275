#include "eval/run/scenario_session.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/math.h"
#include "eval/dataset/dataset_manifest.h"
#include "eval/export/rig_messages.h"
#include "tests/test_util.h"

namespace tofir::eval {
namespace {

core::Scenario Small() {
  return core::LoadScenarioFile(std::string(TOFIR_SOURCE_DIR) + "/tests/data/dataset/small.yaml");
}

// ReplaceDynamic keeps the static BVH and rebuilds the actors: the ground truth it renders must
// be bit-identical to that of a session built from scratch for the new scenario.
TEST(ScenarioSession, ReplaceDynamicMatchesAFreshSession) {
  core::Scenario changed = Small();
  changed.people.pop_back();
  changed.people[0].start_m = core::Vec3(2.5, 0.3, 0);
  changed.people[0].waypoints_m.clear();
  changed.people[0].pose = "crouching";
  core::PersonConfig extra;
  extra.name = "extra";
  extra.start_m = core::Vec3(4.0, -0.6, 0);
  extra.carrying = "tripod";
  changed.people.push_back(extra);
  changed.people.push_back(extra);
  changed.people.back().name = "extra2";
  changed.people.back().start_m = core::Vec3(3.2, 1.0, 0);
  changed.world.air_temperature_c = 18;
  // A dataset spec's rig section moves the rig per frame.
  changed.rig.pose_m = core::Vec3(0.3, 0.1, 1.6);
  changed.rig.rpy_deg = core::Vec3(1, 6, -3);

  ScenarioSession replaced(Small());
  replaced.RenderGroundTruth(0.2, 2);  // render once before, as a dataset run does
  replaced.ReplaceDynamic(changed);
  ScenarioSession fresh(changed);

  const std::vector<sensors::GroundTruthImages> a = replaced.RenderGroundTruth(0.3, 2);
  const std::vector<sensors::GroundTruthImages> b = fresh.RenderGroundTruth(0.3, 2);
  ASSERT_EQ(a.size(), b.size());
  int person_pixels = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].instance.values(), b[i].instance.values()) << "sensor " << i;
    // Bytes, not values: NaN marks pixels without a return.
    ASSERT_EQ(a[i].depth_m.size(), b[i].depth_m.size());
    EXPECT_EQ(std::memcmp(a[i].depth_m.data(), b[i].depth_m.data(), a[i].depth_m.size() * 4), 0)
        << "sensor " << i;
    EXPECT_EQ(a[i].semantic_class.values(), b[i].semantic_class.values()) << "sensor " << i;
    for (uint16_t id : a[i].instance.values()) person_pixels += id >= 1000 && id < 1003;
  }
  // The new people are in view, so the comparison covers them.
  EXPECT_GT(person_pixels, 1000);
  EXPECT_EQ(replaced.world().actors.size(), 3u);
  EXPECT_DOUBLE_EQ(replaced.world().air_temperature_K, fresh.world().air_temperature_K);
  const core::Transform X_WR = replaced.rig().X_WR(replaced.world(), scenes::WorldPose{});
  EXPECT_TRUE(X_WR.isApprox(core::MakeTransform(changed.rig.pose_m, changed.rig.rpy_deg), 1e-12));
}

// WriteFrame encodes and writes the frame's files together (FileBatch): the checksums it reports
// are those of the files as read back, every file is reported, and the bytes do not depend on the
// number of threads encoding them.
TEST(ScenarioSession, WriteFrameReportsTheChecksumsOfEveryFileForAnyThreadCount) {
  ScenarioSession session(Small());
  std::vector<FileTable> tables;
  for (int threads : {1, 2}) {
    const std::filesystem::path dir =
        testing::TempDir("session_files" + std::to_string(threads)) / "frame";
    FrameStats stats;
    session.WriteFrame(0.3, 7, dir.string(), threads, nullptr, &stats);
    FileTable reported;
    for (const io::WrittenFile& f : stats.files) reported[f.path] = {f.sha256, f.bytes};
    const FileTable on_disk = HashFolder(dir.string());
    ASSERT_EQ(reported.size(), on_disk.size());
    for (const auto& [path, e] : on_disk) {
      ASSERT_TRUE(reported.count(path)) << path;
      EXPECT_EQ(reported.at(path).sha256, e.sha256) << path;
      EXPECT_EQ(reported.at(path).bytes, e.bytes) << path;
    }
    EXPECT_TRUE(on_disk.count("labels.json") && on_disk.count("calibration.yaml"));
    EXPECT_GT(stats.files_s, 0.0);
    tables.push_back(on_disk);
  }
  ASSERT_EQ(tables[0].size(), tables[1].size());
  for (const auto& [path, e] : tables[0]) EXPECT_EQ(tables[1].at(path).sha256, e.sha256) << path;
}

// A file that cannot be written (a folder holds its name) fails the frame with an error naming
// it; the batch still attempts every other file and leaves no temporary file behind.
TEST(ScenarioSession, AFailedWriteNamesTheFileAndLeavesNoTemporaryFiles) {
  ScenarioSession session(Small());
  const std::filesystem::path dir = testing::TempDir("session_unwritable") / "frame";
  std::filesystem::create_directories(dir / "labels.json");
  try {
    session.WriteFrame(0.3, 0, dir.string(), 2);
    ADD_FAILURE() << "no error";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("labels.json"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(std::filesystem::is_regular_file(dir / "calibration.yaml"));
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  }
}

// labels.json's vehicle_in_world is the simulated vehicle at the frame time: the scripted motion
// drives straight along the heading at speed_mps (docs/scenario.md), so at t it is at
// start_m + speed t (cos h, sin h) with yaw h. rig_in_vehicle is the scenario's rig.pose_m and
// rpy_deg, and rig_in_world = vehicle_in_world * rig_in_vehicle.
TEST(ScenarioSession, LabelsGiveTheVehiclePoseAndTheRigMount) {
  const core::Scenario scenario =
      core::LoadScenarioFile(std::string(TOFIR_SOURCE_DIR) + "/tests/data/dataset/vehicle.yaml");
  ScenarioSession session(scenario);
  const double t = 0.5;
  const std::filesystem::path dir = testing::TempDir("session_vehicle_labels") / "frame";
  session.WriteFrame(t, 0, dir.string(), 2);
  const nlohmann::json labels = nlohmann::json::parse(std::ifstream(dir / "labels.json"));
  const FramePoses poses = ReadFramePoses(dir.string());  // the keys, as export-mcap reads them

  const double h = core::DegToRad(scenario.vehicle->heading_deg);
  const core::Vec3 start = scenario.vehicle->start_m;
  const core::Vec3 p_W =
      start + scenario.vehicle->speed_mps * t * core::Vec3(std::cos(h), std::sin(h), 0);
  ASSERT_TRUE(poses.X_WV && poses.X_VR);
  const core::Transform& X_WV = *poses.X_WV;
  EXPECT_LT((X_WV.translation() - p_W).norm(), 1e-12);
  EXPECT_TRUE(X_WV.linear().isApprox(
      core::RotationFromRpyDeg(core::Vec3(0, 0, scenario.vehicle->heading_deg)), 1e-12));
  EXPECT_TRUE(X_WV.isApprox(session.PoseAt(t).X_WV, 1e-12));

  EXPECT_EQ(labels.at("rig_mount"), "vehicle");
  const core::Transform& X_VR = *poses.X_VR;
  EXPECT_TRUE(X_VR.isApprox(core::MakeTransform(scenario.rig.pose_m, scenario.rig.rpy_deg), 1e-12));
  EXPECT_TRUE(poses.X_WR.isApprox(X_WV * X_VR, 1e-12));
}

// A rig fixed in the world in a scenario without a vehicle: rig_mount world and no vehicle pose.
TEST(ScenarioSession, LabelsOfAWorldFixedRigHaveNoVehicle) {
  ScenarioSession session(Small());
  const std::filesystem::path dir = testing::TempDir("session_world_labels") / "frame";
  session.WriteFrame(0.3, 0, dir.string(), 2);
  const nlohmann::json labels = nlohmann::json::parse(std::ifstream(dir / "labels.json"));
  EXPECT_EQ(labels.at("rig_mount"), "world");
  EXPECT_FALSE(labels.contains("rig_in_vehicle"));
  EXPECT_FALSE(labels.contains("vehicle_in_world"));
  const FramePoses poses = ReadFramePoses(dir.string());
  EXPECT_FALSE(poses.X_WV || poses.X_VR);
  EXPECT_TRUE(
      poses.X_WR.isApprox(core::MakeTransform(Small().rig.pose_m, Small().rig.rpy_deg), 1e-12));
}

}  // namespace
}  // namespace tofir::eval
