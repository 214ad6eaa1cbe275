// `tofir test` end to end (docs/testing.md): exit codes 0 / 1 / 2, the table, JUnit XML that
// Python's xml.etree reads with one test case per criterion, and reports that do not depend on
// --jobs. The scenarios are short open-loop runs (1 s, one ToF frame at 2 Hz) so the test is
// about the command, not the loop.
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

// The vehicle drives 3 m in the 1 s; the person stands 30 m ahead.
const char* kScenario =
    "name: NAME\n"
    "duration_s: 1\n"
    "world:\n"
    "  type: primitives\n"
    "  objects: [{name: floor, shape: plane, size_m: [60, 20, 0], pose_m: [20, 0, 0]}]\n"
    "people: [{name: walker, start_m: [34, 0, 0]}]\n"
    "vehicle: {type: lhd, start_m: [0, 0, 0], speed_mps: 3}\n"
    "rig:\n"
    "  pose_m: [4.1, 0, 2]\n"
    "  sensors: [{name: tof, model: sr4000, rate_hz: 2}]\n"
    "expect:\n";

void WriteScenario(const fs::path& file, const std::string& name, const std::string& expect) {
  std::string text = kScenario;
  text.replace(text.find("NAME"), 4, name);
  std::ofstream(file) << text << expect;
}

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int TofirTest(const std::string& args, std::string* output) {
  return testing::RunCommand(std::string(TOFIR_CLI) + " test " + args, output);
}

class TestCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    // A folder per process: ctest runs this suite's tests in parallel.
    dir_ = testing::TempDir("test_command_" + std::to_string(getpid()));
    fs::create_directories(dir_ / "suite");
    WriteScenario(dir_ / "suite" / "clear.yaml", "clear",
                  "  collision: {equals: false}\n"
                  "  min_distance_m: {min: 20}\n"
                  "  ttc_at_warning_s: {min: 1.7, optional: true}\n");
    WriteScenario(dir_ / "suite" / "too_close.yaml", "too_close",
                  "  min_distance_m: {max: 5}\n"
                  "  people: {walker: {collision: {equals: false}}}\n");
  }
  fs::path dir_;
};

TEST_F(TestCommand, PassingScenarioExitsZero) {
  std::string out;
  EXPECT_EQ(
      TofirTest((dir_ / "suite" / "clear.yaml").string() + " --out " + (dir_ / "runs").string(),
                &out),
      0)
      << out;
  EXPECT_NE(out.find("clear     collision"), std::string::npos) << out;
  EXPECT_NE(out.find("none (no detector ran (open loop))"), std::string::npos) << out;
  EXPECT_NE(out.find("fail (optional)"), std::string::npos) << out;
  EXPECT_NE(out.find("1 of 1 scenarios passed"), std::string::npos) << out;
  EXPECT_TRUE(fs::exists(dir_ / "runs" / "clear" / "events.json"));
  EXPECT_FALSE(fs::exists(dir_ / "runs" / "clear" / "previews"));
}

TEST_F(TestCommand, FailingCriterionExitsOneAndReportsDoNotDependOnJobs) {
  std::string out;
  const std::string suite = (dir_ / "suite").string();
  ASSERT_EQ(TofirTest(suite + " --jobs 2 --out " + (dir_ / "runs2").string() + " --junit " +
                          (dir_ / "j2.xml").string() + " --json " + (dir_ / "r2.json").string(),
                      &out),
            1)
      << out;
  EXPECT_NE(out.find("1 of 2 scenarios passed"), std::string::npos) << out;
  ASSERT_EQ(TofirTest(suite + " --jobs 1 --out " + (dir_ / "runs2").string() + " --junit " +
                          (dir_ / "j1.xml").string() + " --json " + (dir_ / "r1.json").string(),
                      &out),
            1)
      << out;
  EXPECT_EQ(ReadFile(dir_ / "j1.xml"), ReadFile(dir_ / "j2.xml"));
  EXPECT_EQ(ReadFile(dir_ / "r1.json"), ReadFile(dir_ / "r2.json"));

  // Python's XML parser reads the JUnit report: 5 test cases, 1 failure naming actual and
  // expected.
  const std::string check =
      "import sys, xml.etree.ElementTree as E; r = E.parse(sys.argv[1]).getroot(); "
      "c = r.findall('.//testcase'); f = r.findall('.//failure'); "
      "print(len(c), len(f), f[0].get('message'))";
  ASSERT_EQ(
      testing::RunCommand(
          std::string(TOFIR_PYTHON) + " -c \"" + check + "\" " + (dir_ / "j1.xml").string(), &out),
      0)
      << out;
  EXPECT_EQ(out.rfind("5 1 actual ", 0), 0u) << out;
  EXPECT_NE(out.find("expected ≤ 5 m"), std::string::npos) << out;
  const nlohmann::json results = nlohmann::json::parse(ReadFile(dir_ / "r1.json"));
  EXPECT_FALSE(results["passed"].get<bool>());
  EXPECT_EQ(results["scenarios"][1]["name"], "too_close");
  EXPECT_EQ(results["scenarios"][1]["failed_criteria"], 1);
}

TEST_F(TestCommand, BadInputExitsTwoBeforeRunning) {
  std::string out;
  WriteScenario(dir_ / "bad.yaml", "bad", "  colision: {equals: false}\n");
  EXPECT_EQ(
      TofirTest((dir_ / "bad.yaml").string() + " --out " + (dir_ / "runs_bad").string(), &out), 2);
  EXPECT_NE(out.find("bad.yaml:12:3: expect.colision is not a known key"), std::string::npos)
      << out;
  EXPECT_FALSE(fs::exists(dir_ / "runs_bad"));
  std::ofstream(dir_ / "none.yaml")
      << "rig: {mount: world, sensors: [{name: tof, model: sr4000}]}\n";
  EXPECT_EQ(TofirTest((dir_ / "none.yaml").string(), &out), 2);
  EXPECT_NE(out.find("has no expect section"), std::string::npos) << out;
  EXPECT_EQ(TofirTest((dir_ / "missing.yaml").string(), &out), 2);
  EXPECT_NE(out.find("is neither a scenario file nor a folder"), std::string::npos) << out;
}

}  // namespace
}  // namespace tofir
