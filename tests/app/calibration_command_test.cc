// `tofir refine-calibration`: its help, and bad input as one line with exit code 2 (the
// refinement itself: tests/eval/studies/calibration_refinement_test.cc).
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <string>

#include "tests/test_util.h"

namespace tofir {
namespace {

int RunTofir(const std::string& args, std::string* output) {
  return testing::RunCommand(std::string(TOFIR_CLI) + " " + args, output);
}

int CountLines(const std::string& s) {
  return static_cast<int>(std::count(s.begin(), s.end(), '\n'));
}

TEST(RefineCalibrationCommand, HelpExplainsTheMethodAndOptions) {
  std::string out;
  ASSERT_EQ(RunTofir("refine-calibration --help", &out), 0);
  for (const char* text : {"DATA", "--out", "--tof", "--thermal", "--max-frames", "--parameters",
                           "--amplitude-weight", "--threads", "Nelder-Mead", "JSON summary"}) {
    EXPECT_NE(out.find(text), std::string::npos) << text;
  }
  ASSERT_EQ(RunTofir("--help", &out), 0);
  EXPECT_NE(out.find("refine-calibration"), std::string::npos);
}

TEST(RefineCalibrationCommand, BadInputIsOneLineWithExitCode2) {
  const std::string out_file = (testing::TempDir("refine_cli") / "c.yaml").string();
  std::string out;
  EXPECT_EQ(RunTofir("refine-calibration /no/such/dataset --out " + out_file, &out), 2);
  EXPECT_EQ(CountLines(out), 1) << out;
  EXPECT_NE(out.find("/no/such/dataset"), std::string::npos) << out;

  EXPECT_EQ(RunTofir("refine-calibration /no/such/dataset", &out), 2);  // --out is required
  EXPECT_EQ(CountLines(out), 1) << out;

  EXPECT_EQ(RunTofir("refine-calibration x --out y --parameters yaw", &out), 2);
  EXPECT_EQ(CountLines(out), 1) << out;

  // A folder without frames.
  const auto empty = testing::TempDir("refine_cli_empty");
  EXPECT_EQ(RunTofir("refine-calibration " + empty.string() + " --out " + out_file, &out), 2);
  EXPECT_EQ(CountLines(out), 1) << out;
  EXPECT_NE(out.find("no frames"), std::string::npos) << out;
  EXPECT_FALSE(std::ifstream(out_file).good());
}

}  // namespace
}  // namespace tofir
