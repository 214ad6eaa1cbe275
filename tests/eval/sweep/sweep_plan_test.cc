// The sweep's grid (eval/sweep/sweep_plan.h): --set and --draw parsing, the expansion order and
// run indices, seeds, shards that partition the grid, and every grid point checked by the
// scenario reader before a run, with the --set that gave a rejected value named.
#include "eval/sweep/sweep_plan.h"

#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "core/config_reader.h"
#include "core/error.h"
#include "tests/test_util.h"

namespace tofir::eval {
namespace {

const char* kScenario =
    "name: tiny\n"
    "seed: 11\n"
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

class SweepPlanTest : public ::testing::Test {
 protected:
  // A folder per test: ctest runs this suite's tests in parallel processes.
  void SetUp() override {
    file_ = (testing::TempDir(std::string("sweep_plan_") +
                              ::testing::UnitTest::GetInstance()->current_test_info()->name()) /
             "tiny.yaml")
                .string();
    std::ofstream(file_) << kScenario;
  }
  SweepPlanOptions Options(std::vector<std::string> sets) const {
    SweepPlanOptions o;
    o.scenario_file = file_;
    o.sets = std::move(sets);
    return o;
  }
  // The message of the error the plan throws, or "no error".
  std::string PlanError(const SweepPlanOptions& o) const {
    try {
      SweepPlan plan(o);
    } catch (const core::Error& e) {
      return e.what();
    }
    return "no error";
  }
  std::string file_;
};

TEST(SweepAxis, SplitsValuesAtTopLevelCommas) {
  const SweepAxis a = ParseSweepAxis("vehicle.start_m=[0, 0, 0],[1,2,0],'a,b'");
  EXPECT_EQ(a.key, "vehicle.start_m");
  EXPECT_EQ(a.values, (std::vector<std::string>{"[0, 0, 0]", "[1,2,0]", "'a,b'"}));
  for (const char* bad :
       {"vehicle.speed_mps", "=1,2", "vehicle.speed_mps=", "speed=1,,2", "speed=1,2,1", "a..b=1"}) {
    EXPECT_THROW(ParseSweepAxis(bad), core::Error) << bad;
  }
}

TEST(SweepDraw, ReadsTheDistributions) {
  const SweepDraw u = ParseSweepDraw("media[0].visibility_m=uniform:5:40");
  EXPECT_EQ(u.key, "media[0].visibility_m");
  EXPECT_EQ(u.number.kind, NumberDistribution::Kind::kUniform);
  EXPECT_EQ(u.number.a, 5);
  EXPECT_EQ(u.number.b, 40);
  const SweepDraw c = ParseSweepDraw("people[0].clothing=choice:coat:office");
  EXPECT_TRUE(c.is_choice);
  EXPECT_EQ(c.choice.values, (std::vector<std::string>{"coat", "office"}));
  for (const char* bad : {"k=uniform:5", "k=uniform:5:1", "k=log_uniform:0:2", "k=normal:1:0",
                          "k=int_uniform:1.5:3", "k=beta:1:2", "k=choice", "k=uniform:a:b"}) {
    EXPECT_THROW(ParseSweepDraw(bad), core::Error) << bad;
  }
}

// The first --set varies slowest, the seeds fastest: run k = (a * 3 + b) * 2 + repeat.
TEST_F(SweepPlanTest, ExpandsTheGridInOrder) {
  SweepPlanOptions o = Options({"vehicle.speed_mps=1,3", "media[0].visibility_m=5,10,20"});
  o.repeats = 2;
  const SweepPlan plan(o);
  ASSERT_EQ(plan.RunCount(), 12);
  EXPECT_EQ(plan.PointCount(), 6);
  EXPECT_EQ(plan.seeds(), (std::vector<uint64_t>{11, 12}));  // the scenario's seed, then +1
  const std::vector<std::string> speeds = {"1", "3"}, visibilities = {"5", "10", "20"};
  for (int64_t k = 0; k < plan.RunCount(); ++k) {
    const SweepRun run = plan.Run(k);
    EXPECT_EQ(run.index, k);
    EXPECT_EQ(run.point, k / 2);
    EXPECT_EQ(run.values, (std::vector<std::string>{speeds[k / 6], visibilities[k / 2 % 3]}));
    EXPECT_EQ(run.seed, 11u + k % 2);
  }
}

TEST_F(SweepPlanTest, ScenarioCopiesCarryTheValuesAndTheSeed) {
  SweepPlanOptions o = Options({"vehicle.speed_mps=1,3"});
  o.seeds = {4, 9};
  o.detector = "depth";
  const SweepPlan plan(o);
  const core::Scenario s = ReadScenarioCopy(plan.ScenarioText(plan.Run(3)), "copy.yaml");
  EXPECT_EQ(s.vehicle->speed_mps, 3);
  EXPECT_EQ(s.seed, 9u);
  EXPECT_EQ(s.name, "tiny");
  EXPECT_EQ(s.media[0].visibility_m, 30);
  const core::ConfigNode root = core::ConfigNode::LoadString(plan.ScenarioText(plan.Run(0)), "c");
  EXPECT_EQ(root.Child("detector").Get<std::string>("pipeline"), "depth");
}

TEST_F(SweepPlanTest, DrawsAreDeterministicAndInRange) {
  SweepPlanOptions o = Options({"vehicle.speed_mps=1,3"});
  o.draws = {"media[0].visibility_m=uniform:5:40", "people[0].clothing=choice:coat:office"};
  o.draw_count = 4;
  const SweepPlan plan(o);
  ASSERT_EQ(plan.RunCount(), 8);
  EXPECT_EQ(plan.SettingKeys(),
            (std::vector<std::string>{"vehicle.speed_mps", "media[0].visibility_m",
                                      "people[0].clothing"}));
  o.draw_count = 6;
  const SweepPlan more(o);
  for (int64_t k = 0; k < 4; ++k) {
    const SweepRun run = plan.Run(k);
    const double v = std::stod(run.values[1]);
    EXPECT_GE(v, 5);
    EXPECT_LT(v, 40);
    EXPECT_TRUE(run.values[2] == "coat" || run.values[2] == "office");
    // Draw d is the same at both speeds and with more draws.
    EXPECT_EQ(plan.Run(k + 4).values[1], run.values[1]);
    EXPECT_EQ(more.Run(k).values[1], run.values[1]);
  }
  EXPECT_NE(plan.Run(0).values[1], plan.Run(1).values[1]);
}

TEST(SweepShards, PartitionTheGrid) {
  for (int64_t runs : {1, 7, 12, 100}) {
    for (int n = 1; n <= 5; ++n) {
      std::multiset<int64_t> all;
      for (int i = 0; i < n; ++i) {
        for (int64_t k : ShardRuns(runs, i, n)) {
          EXPECT_EQ(k % n, i);
          all.insert(k);
        }
      }
      ASSERT_EQ(all.size(), static_cast<std::size_t>(runs)) << runs << " " << n;
      int64_t expected = 0;
      for (int64_t k : all) EXPECT_EQ(k, expected++);  // every run once
    }
  }
}

TEST_F(SweepPlanTest, RejectedValuesNameTheirSet) {
  EXPECT_EQ(PlanError(Options({"vehicle.speed_mps=1,-2"}))
                .rfind("--set vehicle.speed_mps=-2: "
                       "vehicle.speed_mps",
                       0),
            0u)
      << PlanError(Options({"vehicle.speed_mps=1,-2"}));
  EXPECT_EQ(PlanError(Options({"media[1].visibility_m=5,10"})),
            "--set media[1].visibility_m=5,10: media has 1 item: no media[1]");
  const std::string unknown = PlanError(Options({"vehicle.sped_mps=3"}));
  EXPECT_EQ(unknown.rfind("--set vehicle.sped_mps=3: vehicle.sped_mps is not a known key", 0), 0u)
      << unknown;
  EXPECT_NE(
      PlanError(Options({"people[0].clothing=coat,silk"})).find("--set people[0].clothing=silk"),
      std::string::npos);
  EXPECT_EQ(PlanError(Options({"detector.pipeline=depth"})), "no error");  // created
  // The rig has no thermal camera: fusion would fail in every run, so it is refused up front.
  EXPECT_EQ(
      PlanError(Options({"detector.pipeline=depth,fusion"}))
          .rfind("--set detector.pipeline=fusion: detector.pipeline fusion needs a thermal camera "
                 "on the rig",
                 0),
      0u);
  EXPECT_NE(PlanError(Options({"seed=1,2"})).find("use --repeats N or --seeds"), std::string::npos);
  EXPECT_NE(PlanError(Options({"media[0]={type: dust},{type: mist}", "media[0].visibility_m=5"}))
                .find("overlap"),
            std::string::npos);
  SweepPlanOptions both = Options({"detector.pipeline=depth"});
  both.detector = "fusion";
  EXPECT_NE(PlanError(both).find("both set detector.pipeline"), std::string::npos);
  EXPECT_NE(PlanError(Options({})).find("needs a --set or --draw"), std::string::npos);
}

}  // namespace
}  // namespace tofir::eval
