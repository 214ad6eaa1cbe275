// `tofir sweep merge` (eval/sweep/sweep_merge.h) on shard folders written here without running
// anything: the merged rows are every run once in index order, and sets that are not the
// complete shards of one sweep are refused with one line naming the folder.
#include "eval/sweep/sweep_merge.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "core/error.h"
#include "eval/sweep/sweep_folder.h"
#include "eval/sweep/sweep_results.h"
#include "io/atomic_file.h"
#include "tests/test_util.h"

namespace tofir::eval {
namespace {

namespace fs = std::filesystem;

const char* kScenario =
    "seed: 3\n"
    "duration_s: 1\n"
    "world:\n"
    "  type: primitives\n"
    "  objects: [{name: floor, shape: plane, size_m: [60, 20, 0], pose_m: [20, 0, 0]}]\n"
    "media: [{type: mist, visibility_m: 30}]\n"
    "people: [{name: walker, start_m: [34, 0, 0]}]\n"
    "vehicle: {type: lhd, start_m: [0, 0, 0], speed_mps: 3}\n"
    "rig:\n"
    "  pose_m: [4.1, 0, 2]\n"
    "  sensors: [{name: tof, model: sr4000, rate_hz: 2}]\n";

class SweepMergeTest : public ::testing::Test {
 protected:
  // A folder per test: ctest runs this suite's tests in parallel processes.
  void SetUp() override {
    dir_ = testing::TempDir(std::string("sweep_merge_") +
                            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    scenario_ = (dir_ / "s.yaml").string();
    std::ofstream(scenario_) << kScenario;
  }
  // Shard i of n of the sweep over `sets`, its rows those of runs that failed (no events).
  std::string WriteShard(const std::string& name, const std::vector<std::string>& sets, int i,
                         int n) {
    SweepPlanOptions o;
    o.scenario_file = scenario_;
    o.sets = sets;
    const SweepPlan plan(o);
    const SweepFolder folder((dir_ / name).string(), plan.RunCount());
    folder.Prepare(ManifestOf(plan, o, i, n), plan.scenario_text(), false);
    CsvTable table;
    table.header = ResultColumns(plan);
    for (int64_t k : ShardRuns(plan.RunCount(), i, n)) {
      const SweepRun run = plan.Run(k);
      const core::Scenario copy = ReadScenarioCopy(plan.ScenarioText(run), "copy");
      table.rows.push_back(ResultRow(plan, run, nullptr, copy, "not run (merge test)"));
    }
    io::WriteFileAtomic(folder.File("results.csv"), CsvText(table));
    return folder.dir();
  }
  std::string MergeError(const std::vector<std::string>& dirs, const std::string& out) {
    try {
      MergeSweeps(dirs, (dir_ / out).string());
    } catch (const core::Error& e) {
      return e.what();
    }
    return "no error";
  }
  fs::path dir_;
  std::string scenario_;
  const std::vector<std::string> sets_ = {"vehicle.speed_mps=1,3",
                                          "media[0].visibility_m=10,20,40"};
};

TEST_F(SweepMergeTest, CombinesTheShardsInRunOrder) {
  const std::string a = WriteShard("a", sets_, 0, 2), b = WriteShard("b", sets_, 1, 2);
  MergeSweeps({b, a}, (dir_ / "merged").string());
  const CsvTable merged =
      ParseCsv(io::ReadFileText((dir_ / "merged" / "results.csv").string()), "merged");
  ASSERT_EQ(merged.rows.size(), 6u);
  for (std::size_t k = 0; k < 6; ++k) EXPECT_EQ(merged.rows[k][0], std::to_string(k));
  EXPECT_EQ(merged.rows[5][1], "3");   // vehicle.speed_mps of run 5
  EXPECT_EQ(merged.rows[5][2], "40");  // media[0].visibility_m
  EXPECT_EQ(ReadSweepManifest((dir_ / "merged").string()).Shard(), "0/1");
  EXPECT_TRUE(fs::exists(dir_ / "merged" / "report.html"));
  EXPECT_EQ(io::ReadFileText((dir_ / "merged" / "scenario.yaml").string()), kScenario);
}

TEST_F(SweepMergeTest, RefusesWhatIsNotOneSweep) {
  const std::string a = WriteShard("a", sets_, 0, 2), b = WriteShard("b", sets_, 1, 2);
  const std::string other =
      WriteShard("other", {"vehicle.speed_mps=1,5", "media[0].visibility_m=10,20,40"}, 1, 2);
  const std::string thirds = WriteShard("thirds", sets_, 1, 3);
  EXPECT_EQ(MergeError({a, other}, "m1"),
            other + ": is another sweep than " + a + " (the --set options differ)");
  EXPECT_EQ(MergeError({a, thirds}, "m2"), thirds + ": is shard 1/3, " + a + " shard 0/2");
  EXPECT_EQ(MergeError({a, a}, "m3"), a + ": is shard 0/2 again");
  EXPECT_EQ(MergeError({a}, "m4"),
            "run 1 is in none of the shards given (shard 1/2 is missing or has not finished: "
            "tofir sweep --resume there)");
  EXPECT_EQ(MergeError({a, (dir_ / "nowhere").string()}, "m5"),
            (dir_ / "nowhere").string() + ": is not a sweep folder (no sweep.json)");
  fs::create_directories(dir_ / "full");
  std::ofstream(dir_ / "full" / "x") << "x";
  EXPECT_EQ(MergeError({a, b}, "full"),
            (dir_ / "full").string() + ": --out must be a new or empty folder");
  EXPECT_FALSE(fs::exists(dir_ / "m1"));
}

TEST_F(SweepMergeTest, RefusesARunInTheWrongShard) {
  const std::string a = WriteShard("a", sets_, 0, 2), b = WriteShard("b", sets_, 1, 2);
  // Shard 1/2 claims run 0 as well.
  const std::string file = b + "/results.csv";
  CsvTable t = ParseCsv(io::ReadFileText(file), file);
  t.rows.push_back(ParseCsv(io::ReadFileText(a + "/results.csv"), "a").rows[0]);
  io::WriteFileAtomic(file, CsvText(t));
  EXPECT_EQ(MergeError({a, b}, "m"), file + ": has run 0, which is not in shard 1/2");
}

}  // namespace
}  // namespace tofir::eval
