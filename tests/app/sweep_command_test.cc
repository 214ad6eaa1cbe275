// `tofir sweep` end to end (docs/sweep.md) on a 2 x 2 grid of a tiny open-loop scenario (1 s, one
// ToF frame at 2 Hz, as tests/app/test_command_test.cc): results.csv read by Python's csv module
// with one row per run in run order and the settings of each scenario copy read back by PyYAML;
// the same CSV byte for byte with --jobs 1 and 2 and from two shards merged; --resume running
// nothing, and completing a sweep killed with SIGKILL; report.html holding the grid's cells; bad
// --set values stopping it before any run.
#include <unistd.h>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "tests/test_util.h"

namespace tofir {
namespace {

namespace fs = std::filesystem;

// The vehicle drives 1 or 3 m in the 1 s; the person stands 30 m ahead in mist.
const char* kScenario =
    "name: tiny\n"
    "seed: 5\n"
    "duration_s: 1\n"
    "world:\n"
    "  type: primitives\n"
    "  objects: [{name: floor, shape: plane, size_m: [60, 20, 0], pose_m: [20, 0, 0]}]\n"
    "media: [{type: mist, visibility_m: 50}]\n"
    "people: [{name: walker, start_m: [34, 0, 0]}]\n"
    "vehicle: {type: lhd, start_m: [0, 0, 0], speed_mps: 3}\n"
    "rig:\n"
    "  pose_m: [4.1, 0, 2]\n"
    "  sensors: [{name: tof, model: sr4000, rate_hz: 2}]\n"
    "expect:\n"
    "  collision: {equals: false}\n"
    "  min_distance_m: {min: MIN}\n";

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int Tofir(const std::string& args, std::string* output) {
  return testing::RunCommand(std::string(TOFIR_CLI) + " " + args, output);
}

class SweepCommand : public ::testing::Test {
 protected:
  // A folder per process: ctest runs this suite's tests in parallel, each in its own process.
  static void SetUpTestSuite() {
    dir_ = new fs::path(testing::TempDir("sweep_command_" + std::to_string(getpid())));
    scenario_ = new std::string((*dir_ / "tiny.yaml").string());
    std::string text = kScenario;
    // Between the two speeds' closest approaches (about 28.7 and 26.7 m: the front of the LHD
    // travels 1 or 3 m), so each speed gives one verdict.
    text.replace(text.find("MIN"), 3, "27.7");
    std::ofstream(*scenario_) << text;
  }
  static void TearDownTestSuite() {
    delete dir_;
    delete scenario_;
  }
  static std::string Grid() {
    return *scenario_ + " --set vehicle.speed_mps=1,3 --set 'media[0].visibility_m=10,30'";
  }
  static fs::path* dir_;
  static std::string* scenario_;
};
fs::path* SweepCommand::dir_ = nullptr;
std::string* SweepCommand::scenario_ = nullptr;

// Python's csv reader on results.csv, PyYAML on each run's copy: rows as JSON objects, with the
// copy's speed, visibility and seed.
nlohmann::json ReadResults(const fs::path& out) {
  const std::string script =
      "import csv, json, sys, yaml; d = sys.argv[1]; "
      "rows = list(csv.DictReader(open(d + '/results.csv', newline=''))); "
      "[r.update(copy=yaml.safe_load(open(d + '/runs/%05d.yaml' % int(r['run'])))) for r in rows]; "
      "print(json.dumps({'header': list(rows[0].keys())[:-1], 'rows': rows}))";
  std::string out_text;
  EXPECT_EQ(testing::RunCommand(
                std::string(TOFIR_PYTHON) + " -c \"" + script + "\" " + out.string(), &out_text),
            0)
      << out_text;
  return nlohmann::json::parse(out_text);
}

TEST_F(SweepCommand, RunsTheGridDeterministicallyAndResumes) {
  std::string out;
  const fs::path one = *dir_ / "jobs1", two = *dir_ / "jobs2";
  ASSERT_EQ(Tofir("sweep " + Grid() + " --jobs 1 --out " + one.string(), &out), 0) << out;
  EXPECT_NE(out.find("[4/4] run 3 (vehicle.speed_mps=3 media[0].visibility_m=30 seed=5)"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("runs/h, ETA"), std::string::npos) << out;

  // One row per run in run order; the first --set varies slowest.
  const nlohmann::json results = ReadResults(one);
  const std::vector<std::string> header = results["header"];
  ASSERT_GE(header.size(), 6u);
  EXPECT_EQ(std::vector<std::string>(header.begin(), header.begin() + 5),
            (std::vector<std::string>{"run", "vehicle.speed_mps", "media[0].visibility_m", "seed",
                                      "tofir_version"}));
  for (const char* column :
       {"collision", "impact_speed_mps", "impact_speed_kmh", "range_at_confirmed_track_m[walker]",
        "expect", "expect_failed", "error"}) {
    EXPECT_NE(std::find(header.begin(), header.end(), column), header.end()) << column;
  }
  const nlohmann::json& rows = results["rows"];
  ASSERT_EQ(rows.size(), 4u);
  const char* speeds[] = {"1", "1", "3", "3"};
  const char* visibilities[] = {"10", "30", "10", "30"};
  std::string version;
  Tofir("--version", &version);
  for (int k = 0; k < 4; ++k) {
    const nlohmann::json& r = rows[k];
    EXPECT_EQ(r["run"], std::to_string(k));
    EXPECT_EQ(r["vehicle.speed_mps"], speeds[k]);
    EXPECT_EQ(r["media[0].visibility_m"], visibilities[k]);
    EXPECT_EQ(r["seed"], "5");
    EXPECT_NE(version.find(r["tofir_version"].get<std::string>()), std::string::npos);
    EXPECT_EQ(r["copy"]["vehicle"]["speed_mps"], std::stod(speeds[k]));
    EXPECT_EQ(r["copy"]["media"][0]["visibility_m"], std::stod(visibilities[k]));
    EXPECT_EQ(r["copy"]["seed"], 5);
    EXPECT_EQ(r["error"], "");
    EXPECT_EQ(r["collision"], "false");
    EXPECT_EQ(r["impact_speed_kmh"], "0");
    // Open loop: no track, so no value (an empty field, not 0).
    EXPECT_EQ(r["range_at_confirmed_track_m[walker]"], "");
    // The verdict follows the distance; a failure names the criterion and both values.
    const double min_distance = std::stod(r["min_distance_m"].get<std::string>());
    EXPECT_EQ(r["expect"], min_distance >= 27.7 ? "pass" : "fail") << min_distance;
    if (r["expect"] == "fail") {
      EXPECT_EQ(r["expect_failed"].get<std::string>().rfind("min_distance_m: ", 0), 0u);
      EXPECT_NE(r["expect_failed"].get<std::string>().find("(expected ≥ 27.7 m)"),
                std::string::npos);
    }
    EXPECT_TRUE(fs::exists(one / "runs" / ("0000" + std::to_string(k)) / "events.json"));
  }
  EXPECT_EQ(rows[0]["expect"], "pass");  // 1 m/s stays farther away than 3 m/s
  EXPECT_EQ(rows[2]["expect"], "fail");

  // Two at a time: the same CSV, byte for byte.
  ASSERT_EQ(Tofir("sweep " + Grid() + " --jobs 2 --out " + two.string(), &out), 0) << out;
  EXPECT_EQ(ReadFile(one / "results.csv"), ReadFile(two / "results.csv"));

  // --resume finds every run complete and runs none.
  const auto written = fs::last_write_time(one / "runs" / "00002" / "events.json");
  ASSERT_EQ(Tofir("sweep " + Grid() + " --resume --out " + one.string(), &out), 0) << out;
  EXPECT_NE(out.find("0 to run (4 complete)"), std::string::npos) << out;
  EXPECT_EQ(out.find("[1/"), std::string::npos) << out;
  EXPECT_EQ(fs::last_write_time(one / "runs" / "00002" / "events.json"), written);
  EXPECT_EQ(ReadFile(one / "results.csv"), ReadFile(two / "results.csv"));

  // Without --resume a used folder is refused.
  EXPECT_EQ(Tofir("sweep " + Grid() + " --out " + one.string(), &out), 2);
  EXPECT_NE(out.find("pass --resume"), std::string::npos) << out;

  // The report: one grid cell per speed and visibility, no network.
  const std::string report = ReadFile(one / "report.html");
  std::size_t cells = 0;
  for (std::size_t at = report.find("class=\"cell\""); at != std::string::npos;
       at = report.find("class=\"cell\"", at + 1)) {
    ++cells;
  }
  EXPECT_EQ(cells, 4u);
  EXPECT_NE(report.find("data-speed=\"3\" data-visibility=\"30\" data-runs=\"1\" "
                        "data-bands=\"1,0,0,0,0\""),
            std::string::npos);
  EXPECT_NE(report.find("d_req(1 m/s)"), std::string::npos);
  EXPECT_NE(report.find("no confirmed track"), std::string::npos);
  EXPECT_EQ(report.find("src=\"http"), std::string::npos);
  EXPECT_EQ(report.find("<script"), std::string::npos);
}

TEST_F(SweepCommand, ShardsMergeIntoTheWholeSweep) {
  std::string out;
  const fs::path s0 = *dir_ / "shard0", s1 = *dir_ / "shard1", whole = *dir_ / "whole";
  const std::string grid = *scenario_ + " --set vehicle.speed_mps=1,3";
  ASSERT_EQ(Tofir("sweep " + grid + " --shard 0/2 --out " + s0.string(), &out), 0) << out;
  ASSERT_EQ(Tofir("sweep " + grid + " --shard 1/2 --out " + s1.string(), &out), 0) << out;
  EXPECT_TRUE(fs::exists(s0 / "runs" / "00000" / "events.json"));
  EXPECT_FALSE(fs::exists(s0 / "runs" / "00001"));
  ASSERT_EQ(Tofir("sweep merge " + s1.string() + " " + s0.string() + " --out " +
                      (*dir_ / "merged").string(),
                  &out),
            0)
      << out;
  ASSERT_EQ(Tofir("sweep " + grid + " --out " + whole.string(), &out), 0) << out;
  EXPECT_EQ(ReadFile(*dir_ / "merged" / "results.csv"), ReadFile(whole / "results.csv"));
  EXPECT_TRUE(fs::exists(*dir_ / "merged" / "report.html"));
}

// SIGKILL to the sweep and its runs once a row is in results.csv: the CSV is still a valid one
// of the runs finished, and --resume completes the sweep to the same CSV as one go.
TEST_F(SweepCommand, AKilledSweepLeavesAValidCsvAndResumes) {
  std::string out;
  const fs::path killed = *dir_ / "killed", whole = *dir_ / "unkilled";
  const std::string grid = *scenario_ + " --set vehicle.speed_mps=1,2,3,4 --jobs 1";
  const std::string csv = (killed / "results.csv").string();
  const std::string script = "setsid " + std::string(TOFIR_CLI) + " sweep " + grid + " --out " +
                             killed.string() +
                             " 2>/dev/null & pid=$!; "
                             "for i in $(seq 600); do [ \"$(wc -l < " +
                             csv +
                             " 2>/dev/null)\" -ge 2 ] 2>/dev/null && break; sleep 0.05; "
                             "done; kill -9 -- -$pid; wait $pid; echo killed $?";
  ASSERT_EQ(testing::RunCommand("bash -c '" + script + "'", &out), 0) << out;
  EXPECT_NE(out.find("killed 137"), std::string::npos) << out;
  const std::string check =
      "import csv, sys; rows = list(csv.DictReader(open(sys.argv[1], newline=''))); "
      "print(len(rows), all(r['error'] == '' for r in rows))";
  ASSERT_EQ(testing::RunCommand(std::string(TOFIR_PYTHON) + " -c \"" + check + "\" " + csv, &out),
            0)
      << out;
  const int rows = std::stoi(out);
  EXPECT_GE(rows, 1) << out;
  EXPECT_LT(rows, 4) << out;
  EXPECT_NE(out.find("True"), std::string::npos) << out;
  ASSERT_EQ(Tofir("sweep " + grid + " --resume --out " + killed.string(), &out), 0) << out;
  EXPECT_NE(out.find("(" + std::to_string(rows) + " complete)"), std::string::npos) << out;
  ASSERT_EQ(Tofir("sweep " + grid + " --out " + whole.string(), &out), 0) << out;
  EXPECT_EQ(ReadFile(killed / "results.csv"), ReadFile(whole / "results.csv"));
}

TEST_F(SweepCommand, BadValuesStopItBeforeAnyRun) {
  std::string out;
  const fs::path bad = *dir_ / "bad";
  EXPECT_EQ(
      Tofir("sweep " + *scenario_ + " --set 'media[2].visibility_m=5' --out " + bad.string(), &out),
      2);
  EXPECT_NE(out.find("tofir: error: --set media[2].visibility_m=5: media has 1 item: no "
                     "media[2]"),
            std::string::npos)
      << out;
  EXPECT_EQ(
      Tofir("sweep " + *scenario_ + " --set vehicle.speed_mps=1,-3 --out " + bad.string(), &out),
      2);
  EXPECT_NE(out.find("--set vehicle.speed_mps=-3: vehicle.speed_mps"), std::string::npos) << out;
  EXPECT_EQ(out.find("\n", out.find("error")), out.size() - 1) << out;  // one line
  EXPECT_FALSE(fs::exists(bad));
}

}  // namespace
}  // namespace tofir
